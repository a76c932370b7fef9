//! How finely the parallel loops split. A fork-join of the rayon pool
//! costs about as much as a few thousand items of a loop that only copies
//! (waking the other worker included), so such a loop splits only into
//! pieces of [`LIGHT`] items or more: the image loops (copies from the
//! sources, a few hundred to a few thousand images) run on one thread on
//! a paper case and spread over all on the large dam breaks.
//!
//! Measured on T1 at 0.010 m with `sph-run --profile` (2 threads,
//! interleaved, three runs each): the turbulence phase, which copies nu_T,
//! k and eps to the images, fell from 57-94 to 41-44 us a step. The same
//! floor on the particle loops (predictor, corrector, packing) gave nothing
//! measurable on T1 and cost the 5k dam break 5 % (BENCHMARKS.md "Session
//! 21"): they keep rayon's adaptive split.

/// Fewest items per piece of a loop that copies (the image updates).
pub const LIGHT: usize = 4096;

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;

/// Fewest particles for which [`HotWorkers`] lets the other workers sleep.
pub const SPIN_BELOW: usize = 8000;

/// Keeps the other workers of the current rayon pool looking for work
/// while it lives, instead of letting them fall asleep between two
/// parallel loops (the busy wait of OpenMP's `OMP_WAIT_POLICY=active`).
///
/// A step of a paper case has about ten parallel loops with serial work
/// between them (the buffers, the walls, the time step). An idle rayon
/// worker yields for a few tens of microseconds and then sleeps, and on
/// this host's virtual CPUs waking it costs more than a light loop's whole
/// work. Each other worker here runs one job that steals any pending work
/// of the pool and spins between jobs, until the guard is dropped. It
/// burns its core meanwhile: use it only with a core per worker.
///
/// It pays where the loops are short: on two threads, interleaved
/// `sph-bench` rounds (session 27) gave T1 at 0.010 m (2 600 particles)
/// +3..+7 % and the 5k dam break +4.5 %, but T1 at 0.005 m (10 600) -3..-5 %
/// and the 20k dam break -1 %, whose loops outlast a wake-up. So it spins
/// only for fewer than [`SPIN_BELOW`] particles. Created outside a rayon
/// pool, in a pool of one thread, or for more particles, it does nothing.
#[derive(Debug)]
pub struct HotWorkers {
    stop: Arc<AtomicBool>,
    spinning: Arc<AtomicUsize>,
}

impl HotWorkers {
    /// Start the spinning jobs on every worker of the current pool but the
    /// calling one, for a step loop over `particles` particles.
    pub fn start(particles: usize) -> Self {
        let stop = Arc::new(AtomicBool::new(false));
        let spinning = Arc::new(AtomicUsize::new(0));
        if let Some(caller) = rayon::current_thread_index() {
            if rayon::current_num_threads() > 1 && particles < SPIN_BELOW {
                let (flag, count) = (Arc::clone(&stop), Arc::clone(&spinning));
                rayon::spawn_broadcast(move |ctx| {
                    if ctx.index() == caller {
                        return;
                    }
                    count.fetch_add(1, Ordering::SeqCst);
                    while !flag.load(Ordering::Relaxed) {
                        if rayon::yield_now() != Some(rayon::Yield::Executed) {
                            std::hint::spin_loop();
                        }
                    }
                    count.fetch_sub(1, Ordering::SeqCst);
                });
            }
        }
        Self { stop, spinning }
    }

    /// How many workers spin for this guard now, from when a worker picks
    /// its job up until it sees the guard dropped.
    pub fn spinning(&self) -> usize {
        self.spinning.load(Ordering::SeqCst)
    }
}

impl Drop for HotWorkers {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
    }
}

#[cfg(test)]
mod tests {
    use super::{HotWorkers, SPIN_BELOW};
    use rayon::prelude::*;
    use std::sync::atomic::Ordering;
    use std::sync::Arc;

    /// The spinning worker takes the pool's work: one side of a join that
    /// waits for the other side can only finish if that side is stolen.
    /// Parallel loops give the serial answer, and the worker lets go when
    /// the guard drops.
    #[test]
    fn hot_workers_take_part_and_let_go() {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        let (sum, count) = pool.install(|| {
            let hot = HotWorkers::start(1000);
            wait_for(|| hot.spinning() == 1);
            let me = rayon::current_thread_index();
            let stolen = std::sync::atomic::AtomicBool::new(false);
            let ((), thief) = rayon::join(
                || wait_for(|| stolen.load(Ordering::SeqCst)),
                || {
                    stolen.store(true, Ordering::SeqCst);
                    rayon::current_thread_index()
                },
            );
            assert_ne!(thief, me);
            let mut sum = 0u64;
            for _ in 0..100 {
                sum += (0..20_000u64).into_par_iter().sum::<u64>();
            }
            (sum, Arc::clone(&hot.spinning))
        });
        assert_eq!(sum, 100 * (20_000 * 19_999 / 2));
        wait_for(|| count.load(Ordering::SeqCst) == 0);
        drop(pool);
    }

    /// No spinning for a large scene, in a pool of one thread, or outside
    /// any pool.
    #[test]
    fn hot_workers_stay_idle_where_they_do_not_pay() {
        let two = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        for (pool, particles) in [(&two, SPIN_BELOW), (&one, 10)] {
            pool.install(|| {
                let hot = HotWorkers::start(particles);
                let _: u64 = (0..10_000u64).into_par_iter().sum();
                std::thread::sleep(std::time::Duration::from_millis(20));
                assert_eq!(hot.spinning(), 0, "{particles} particles");
            });
        }
        assert_eq!(HotWorkers::start(10).spinning(), 0);
    }

    /// Wait up to 5 s for `done`.
    fn wait_for(done: impl Fn() -> bool) {
        let t0 = std::time::Instant::now();
        while !done() {
            assert!(t0.elapsed().as_secs() < 5, "timed out");
            std::thread::yield_now();
        }
    }
}
