//! CPU time of each thread of this process, for the progress log: a worker
//! that idles while another works shows as an uneven split. Linux only
//! (`/proc/self/task/*/stat`); elsewhere the list is empty.

use std::collections::BTreeMap;

/// Clock ticks per second of the `utime` and `stime` fields (Linux fixes
/// `USER_HZ` at 100 on every architecture it exports `/proc` for).
const TICKS_PER_S: f64 = 100.0;

/// CPU seconds (user + system) of every thread, by thread id.
pub fn thread_cpu_seconds() -> BTreeMap<u32, f64> {
    let mut out = BTreeMap::new();
    let Ok(tasks) = std::fs::read_dir("/proc/self/task") else {
        return out;
    };
    for task in tasks.flatten() {
        let Some(tid) = task.file_name().to_str().and_then(|s| s.parse::<u32>().ok()) else {
            continue;
        };
        if let Some(s) = std::fs::read_to_string(task.path().join("stat"))
            .ok()
            .and_then(|text| parse_stat(&text))
        {
            out.insert(tid, s);
        }
    }
    out
}

/// utime + stime [s] of one `stat` line. The command name (field 2) is in
/// parentheses and may hold spaces, so the fields are counted after its
/// closing parenthesis: state is field 3, utime field 14, stime field 15.
fn parse_stat(text: &str) -> Option<f64> {
    let rest = &text[text.rfind(')')? + 1..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let utime: f64 = fields.get(11)?.parse().ok()?;
    let stime: f64 = fields.get(12)?.parse().ok()?;
    Some((utime + stime) / TICKS_PER_S)
}

/// CPU seconds each thread used between two readings, largest first,
/// leaving out threads that used less than `min_s`.
pub fn busy_between(before: &BTreeMap<u32, f64>, after: &BTreeMap<u32, f64>, min_s: f64) -> Vec<f64> {
    let mut used: Vec<f64> = after
        .iter()
        .map(|(tid, &t)| t - before.get(tid).copied().unwrap_or(0.0))
        .filter(|&d| d >= min_s)
        .collect();
    used.sort_by(|a, b| b.total_cmp(a));
    used
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stat_fields_are_counted_after_the_command_name() {
        // A command name with spaces and a parenthesis, utime 250, stime 50.
        let line = "1234 (odd (name) x) R 1 2 3 4 5 6 7 8 9 10 250 50 0 0 20 0 3 0 100";
        assert_eq!(parse_stat(line), Some(3.0));
        assert_eq!(parse_stat("garbage"), None);
    }

    #[test]
    fn a_thread_that_burns_cpu_shows_in_the_split() {
        let before = thread_cpu_seconds();
        if before.is_empty() {
            return; // not Linux: nothing to read
        }
        // Spin until some thread's reading has grown by 0.2 s (the spinning
        // one's), or give up after 20 s of wall time.
        let worker = std::thread::spawn(move || {
            let t = std::time::Instant::now();
            let mut x = 0u64;
            loop {
                for _ in 0..1_000_000 {
                    x = x.wrapping_mul(6364136223846793005).wrapping_add(1);
                }
                std::hint::black_box(x);
                let used = busy_between(&before, &thread_cpu_seconds(), 0.0);
                if used.first().is_some_and(|&s| s >= 0.2) || t.elapsed().as_secs() >= 20 {
                    return used;
                }
            }
        });
        let used = worker.join().unwrap();
        assert!(used.first().is_some_and(|&s| s >= 0.2), "{used:?}");
    }
}
