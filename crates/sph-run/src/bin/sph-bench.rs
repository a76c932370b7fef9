//! `sph-bench`: throughput of the step loop in particle-steps per second.
//!
//! Every configuration (scene x threads) runs in its own child process, so
//! that its peak resident memory (VmHWM) is its own. A child builds the
//! scene (timed as start-up), takes a few warm-up steps, then times a fixed
//! number of steps; output is never written. The driver runs every
//! configuration `--rounds` times (3 by default), the rounds interleaved, and
//! prints and writes to `reports/bench/bench.csv` each configuration's median
//! round with the rounds' lowest and highest rate, then the speed issue's
//! targets read off the medians: a single timing on this shared host moves by
//! 20-50 % from one run to the next (BENCHMARKS.md).
//!
//! Rate = mean fluid particles x steps / wall seconds of the timed steps.
//! Each line ends with the processor it ran on (`sph_run::host`): the same
//! binary reads three times slower on one EPYC of this sandbox than on
//! another.

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::Instant;

use anyhow::{bail, Context, Result};
use clap::Parser;
use sph_core::{HotWorkers, Simulation};
use sph_run::load_case;
use sph_run::scenes::build_scene;

#[derive(Parser, Debug)]
#[command(
    version,
    about = "Step-loop throughput (particle-steps per second) of the benchmark scenes"
)]
struct Args {
    /// Run one configuration (child mode) and print its CSV line.
    #[arg(long, value_name = "SCENE")]
    one: Option<String>,
    /// Threads of the child.
    #[arg(long, default_value_t = 1)]
    threads: usize,
    /// Thread counts of the driver.
    #[arg(long, value_delimiter = ',', default_value = "1,2")]
    thread_counts: Vec<usize>,
    /// Only the smaller scenes (a smoke test).
    #[arg(long)]
    quick: bool,
    /// Only these scenes (repeatable; all by default): more rounds of a
    /// few scenes for a ratio such as the two-thread gain.
    #[arg(long = "scene", value_name = "SCENE")]
    scenes: Vec<String>,
    /// CSV to write.
    #[arg(long, default_value = "reports/bench/bench.csv")]
    csv: PathBuf,
    /// Timings of each configuration; the CSV and the table give the median
    /// and the spread.
    #[arg(long, default_value_t = 3)]
    rounds: usize,
    /// Repository root (where cases/ is).
    #[arg(long, default_value = ".")]
    root: PathBuf,
    /// Extra case override for every scene, after the scene's own (e.g.
    /// numerics.pair_precision=single); repeatable.
    #[arg(long, value_name = "SECTION.KEY=VALUE")]
    set: Vec<String>,
}

/// A benchmark scene: a case file with overrides and a step count.
struct Bench {
    name: &'static str,
    what: &'static str,
    case: &'static str,
    set: &'static [&'static str],
    steps: u64,
    quick: bool,
}

/// Dam-break spacings give about 5 000, 20 000, 80 000 and 320 000 particles
/// (column 0.05715 m x 0.1143 m); the channel scenes start full
/// (`initially_dry = false`) so the particle count is that of the developed
/// flow, and the timed steps end well before the start-up wave matters.
const BENCHES: &[Bench] = &[
    Bench {
        name: "dam_break_5k",
        what: "dam break, about 5 000 particles",
        case: "cases/validation/dam_break.toml",
        set: &["particles.spacing=0.001143"],
        steps: 2000,
        quick: true,
    },
    Bench {
        name: "dam_break_5k_single",
        what: "dam break, about 5 000 particles, single-precision pair terms",
        case: "cases/validation/dam_break.toml",
        set: &["particles.spacing=0.001143", "numerics.pair_precision=single"],
        steps: 2000,
        quick: true,
    },
    Bench {
        name: "dam_break_20k",
        what: "dam break, about 20 000 particles",
        case: "cases/validation/dam_break.toml",
        set: &["particles.spacing=0.0005715"],
        steps: 500,
        quick: true,
    },
    Bench {
        name: "dam_break_80k",
        what: "dam break, about 80 000 particles",
        case: "cases/validation/dam_break.toml",
        set: &["particles.spacing=0.00028575"],
        steps: 150,
        quick: false,
    },
    Bench {
        name: "dam_break_320k",
        what: "dam break, about 320 000 particles",
        case: "cases/validation/dam_break.toml",
        set: &["particles.spacing=0.000142875"],
        steps: 40,
        quick: false,
    },
    Bench {
        name: "T1_dx010_mixing_length",
        what: "T1 at 0.010 m: buffers, ghosts, mixing length, double-precision pair terms",
        case: "cases/T1.toml",
        set: &["scene.initially_dry=false", "numerics.pair_precision=double"],
        steps: 1000,
        quick: true,
    },
    Bench {
        name: "T1_dx010_mixing_length_single",
        what: "T1 at 0.010 m: buffers, ghosts, mixing length, single-precision pair terms",
        case: "cases/T1.toml",
        set: &["scene.initially_dry=false", "numerics.pair_precision=single"],
        steps: 1000,
        quick: true,
    },
    Bench {
        name: "T1_dx005_mixing_length",
        what: "T1 at 0.005 m: buffers, ghosts, mixing length, double-precision pair terms",
        case: "cases/T1.toml",
        set: &[
            "scene.initially_dry=false",
            "particles.spacing=0.005",
            "numerics.pair_precision=double",
        ],
        steps: 300,
        quick: false,
    },
    Bench {
        name: "T1_dx010_k_epsilon",
        what: "T1 at 0.010 m with k-epsilon, double-precision pair terms",
        case: "cases/T1b.toml",
        set: &[
            "scene.initially_dry=false",
            "particles.spacing=0.01",
            "numerics.pair_precision=double",
        ],
        steps: 1000,
        quick: true,
    },
];

/// The child's line: one timing of one configuration.
const CHILD_FIELDS: usize = 10;

/// The CSV: per configuration, the median round's timing, the spread of the
/// rounds' rates, and the memory.
const HEADER: &str = "scene,particles,threads,steps,rounds,startup_s,wall_s,particle_steps_per_s,\
                      rate_min,rate_max,peak_rss_bytes,bytes_per_particle,cpu";

fn main() -> ExitCode {
    let args = Args::parse();
    let result = match &args.one {
        Some(name) => run_one(&args.root, name, args.threads, &args.set).map(|line| println!("{line}")),
        None => drive(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// One child's timing: its CSV fields (the processor last, whole).
struct Sample {
    fields: Vec<String>,
    rate: f64,
}

impl Sample {
    fn parse(line: &str) -> Result<Self> {
        let fields: Vec<String> = line.splitn(CHILD_FIELDS, ',').map(str::to_string).collect();
        if fields.len() != CHILD_FIELDS {
            bail!("child line with {} fields, not {CHILD_FIELDS}: {line}", fields.len());
        }
        let rate = fields[6]
            .parse()
            .with_context(|| format!("child rate {:?}", fields[6]))?;
        Ok(Self { fields, rate })
    }
}

/// The median of `items` by `key` (the lower of the middle two for an even
/// count, so that it is one of the items).
fn lower_median<T>(mut items: Vec<T>, key: impl Fn(&T) -> f64) -> T {
    items.sort_by(|a, b| key(a).total_cmp(&key(b)));
    let mid = (items.len() - 1) / 2;
    items.swap_remove(mid)
}

/// A configuration's rounds.
struct Config<'a> {
    bench: &'a Bench,
    threads: usize,
    samples: Vec<Sample>,
}

impl Config<'_> {
    /// The median round.
    fn median(&self) -> &Sample {
        lower_median(self.samples.iter().collect(), |s| s.rate)
    }

    fn spread(&self) -> (f64, f64) {
        let rates = self.samples.iter().map(|s| s.rate);
        (rates.clone().fold(f64::INFINITY, f64::min), rates.fold(0.0, f64::max))
    }

    fn csv_line(&self) -> String {
        let m = &self.median().fields;
        let (lo, hi) = self.spread();
        format!(
            "{},{},{},{},{},{},{},{},{lo:.4e},{hi:.4e},{},{},{}",
            m[0],
            m[1],
            m[2],
            m[3],
            self.samples.len(),
            m[4],
            m[5],
            m[6],
            m[7],
            m[8],
            m[9]
        )
    }
}

/// Runs every configuration `--rounds` times, the rounds interleaved (each
/// round runs every scene at every thread count before the next begins), so
/// that a slow phase of the host falls on every configuration alike rather
/// than on one; reports each configuration's median round.
fn drive(args: &Args) -> Result<()> {
    if args.rounds == 0 {
        bail!("--rounds: at least 1");
    }
    if let Some(name) = args
        .scenes
        .iter()
        .find(|n| BENCHES.iter().all(|b| b.name != n.as_str()))
    {
        bail!("--scene {name}: no such benchmark scene");
    }
    let exe = std::env::current_exe()?;
    let mut configs: Vec<Config> = BENCHES
        .iter()
        .filter(|b| b.quick || !args.quick)
        .filter(|b| args.scenes.is_empty() || args.scenes.iter().any(|n| n == b.name))
        .flat_map(|bench| {
            args.thread_counts.iter().map(move |&threads| Config {
                bench,
                threads,
                samples: Vec::new(),
            })
        })
        .collect();
    eprintln!("cpu: {}", sph_run::host::cpu_description());
    for round in 1..=args.rounds {
        eprintln!("round {round} of {}", args.rounds);
        for c in &mut configs {
            let out = Command::new(&exe)
                .arg("--one")
                .arg(c.bench.name)
                .arg("--threads")
                .arg(c.threads.to_string())
                .arg("--root")
                .arg(&args.root)
                .args(args.set.iter().flat_map(|s| ["--set", s.as_str()]))
                .output()
                .with_context(|| format!("{}: cannot start the child", exe.display()))?;
            if !out.status.success() {
                bail!("{}: {}", c.bench.name, String::from_utf8_lossy(&out.stderr).trim());
            }
            let sample = Sample::parse(String::from_utf8(out.stdout)?.trim())?;
            eprintln!(
                "  {:<30} {} thr  {:.3e} p-steps/s",
                c.bench.name, c.threads, sample.rate
            );
            c.samples.push(sample);
        }
    }
    print_table(&configs, args.rounds);
    print_targets(&configs);
    let lines: Vec<String> = std::iter::once(HEADER.to_string())
        .chain(configs.iter().map(Config::csv_line))
        .collect();
    if let Some(dir) = args.csv.parent() {
        std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create", dir.display()))?;
    }
    sph_run::atomic::write(&args.csv, (lines.join("\n") + "\n").as_bytes())?;
    eprintln!("wrote {}", args.csv.display());
    Ok(())
}

fn print_table(configs: &[Config], rounds: usize) {
    eprintln!(
        "\n{:<30} {:>9} {:>3} {:>6} {:>9} {:>8} {:>12} {:>21} {:>10}",
        "scene", "particles", "thr", "steps", "startup", "wall", "p-steps/s", "rounds: min - max", "B/particle"
    );
    let mut what = "";
    for c in configs {
        if c.bench.what != what {
            what = c.bench.what;
            eprintln!("# {what}");
        }
        let median = c.median();
        let m = &median.fields;
        let (lo, hi) = c.spread();
        eprintln!(
            "{:<30} {:>9} {:>3} {:>6} {:>8}s {:>7}s {:>12.4e} {:>2}: {:.3e} - {:.3e} {:>10}",
            m[0], m[1], m[2], m[3], m[4], m[5], median.rate, rounds, lo, hi, m[8]
        );
    }
}

/// The speed issue's targets, from the medians (a line only for the
/// configurations this run has).
fn print_targets(configs: &[Config]) {
    let find = |name: &str, threads: usize| configs.iter().find(|c| c.bench.name == name && c.threads == threads);
    let rate = |name: &str, threads: usize| find(name, threads).map(|c| c.median().rate);
    eprintln!("\ntargets (medians):");
    let verdict = |ok: bool| if ok { "met" } else { "not met" };
    for (name, target) in [
        ("T1_dx010_mixing_length_single", 3.0e6),
        ("T1_dx010_mixing_length", 3.0e6),
        ("dam_break_5k", 3.5e6),
        ("dam_break_5k_single", 3.5e6),
    ] {
        if let Some(r) = rate(name, 2) {
            eprintln!(
                "  {name}, 2 threads: {r:.3e} p-steps/s, target {target:.1e}: {}",
                verdict(r >= target)
            );
        }
    }
    if let (Some(small), Some(large)) = (rate("dam_break_5k", 1), rate("dam_break_320k", 1)) {
        let ratio = small / large;
        eprintln!(
            "  time per particle-step, 320k over 5k, 1 thread: {ratio:.2}, target at most 1.3: {}",
            verdict(ratio <= 1.3)
        );
    }
    if let (Some(one), Some(two)) = (find("dam_break_80k", 1), find("dam_break_80k", 2)) {
        // Each round's two-thread rate over the same round's one-thread rate.
        let mut gains: Vec<f64> = one
            .samples
            .iter()
            .zip(&two.samples)
            .map(|(a, b)| b.rate / a.rate)
            .collect();
        gains.sort_by(f64::total_cmp);
        let gain = lower_median(gains.clone(), |&g| g);
        eprintln!(
            "  80k dam break, 2 threads over 1 (median of the rounds' ratios {}): {gain:.2}, target at least 1.8: {}",
            gains.iter().map(|g| format!("{g:.2}")).collect::<Vec<_>>().join(", "),
            verdict(gain >= 1.8)
        );
    }
    if let Some(c) = find("dam_break_320k", 1) {
        let bytes: f64 = c.median().fields[8].parse().unwrap_or(f64::NAN);
        eprintln!(
            "  memory at 320k particles: {bytes:.0} B/particle, target under 1024: {}",
            verdict(bytes < 1024.0)
        );
    }
}

fn run_one(root: &Path, name: &str, threads: usize, extra: &[String]) -> Result<String> {
    let Some(b) = BENCHES.iter().find(|b| b.name == name) else {
        bail!("no benchmark scene {name}");
    };
    let set: Vec<String> = b
        .set
        .iter()
        .map(|s| s.to_string())
        .chain(extra.iter().cloned())
        .collect();
    let case = load_case(&root.join(b.case), &set).map_err(|e| anyhow::anyhow!("{e}"))?;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build()?;
    pool.install(|| {
        let started = Instant::now();
        let mut sim = Simulation::new(build_scene(&case).scene).map_err(|e| anyhow::anyhow!("{name}: {e}"))?;
        let startup = started.elapsed().as_secs_f64();
        let _hot = HotWorkers::start(sim.n_fluid());
        for _ in 0..10 {
            let dt = sim.stable_dt();
            sim.step(dt).map_err(|e| anyhow::anyhow!("{name}: warm-up: {e}"))?;
        }
        let mut particle_steps = 0.0;
        let started = Instant::now();
        for _ in 0..b.steps {
            let dt = sim.stable_dt();
            sim.step(dt).map_err(|e| anyhow::anyhow!("{name}: {e}"))?;
            particle_steps += sim.n_fluid() as f64;
        }
        let wall = started.elapsed().as_secs_f64();
        let particles = particle_steps / b.steps as f64;
        let peak = peak_rss_bytes();
        Ok(format!(
            "{},{:.0},{},{},{:.3},{:.3},{:.4e},{},{:.0},{}",
            b.name,
            particles,
            threads,
            b.steps,
            startup,
            wall,
            particle_steps / wall,
            peak,
            peak as f64 / particles,
            sph_run::host::csv_field(&sph_run::host::cpu_description())
        ))
    })
}

/// Peak resident set size of this process [bytes] (Linux VmHWM; 0 elsewhere).
fn peak_rss_bytes() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|kb| kb.parse::<u64>().ok())
        })
        .map_or(0, |kb| kb * 1024)
}
