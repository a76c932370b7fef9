//! `jump-probe FRAMES.parquet -o PROBES.parquet [--distances D,...] [--spin-up SECONDS]`

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::Parser;
use jump_probe::{run, BedSeries, Options, DEFAULT_SPIN_UP};

/// Probe series of a hydraulic jump from SPH particle frames.
///
/// Reads frames.parquet (one row per fluid particle per frame: t, id, x, y,
/// u, v, p, rho, vort; key-value metadata `geometry` with a `channel`
/// object) and writes PROBES.parquet, a long table (signal utf8, d f64
/// nullable, t f64 in s, value f64) with, per frame after the spin-up:
/// toe_x [m]; eta_up, eta_down [m] (absolute elevation of the free
/// surface); p [Pa] at the bed and u, v [m/s] 0.01 m above the bed at each
/// distance d downstream of the time-averaged toe; jump_type (0 = A-jump,
/// 1 = wave jump, 2 = B-jump), circulation [m^2/s] (the summed vorticity of
/// the roller window beside the drop, negative clockwise) and face_load
/// (the drop face's load over the B-jump limit's, k = 1 on that limit).
///
/// Free surface: colour function (Wendland C2, support 2h) = 0.5 along a
/// vertical line, spray and small voids filtered. Toe: first column where
/// the surface rises half-way from the supercritical to the tailwater
/// surface, traced back to the 20 % rise. Stations: eta_up midway between
/// inflow and mean toe, eta_down 6 yt downstream of the mean toe. Bed
/// pressure: Shepard average of neighbours' pressures carried
/// hydrostatically to the bed. Jump type: A-jump when the toe is upstream of
/// the drop, else the sense of the roller beside the drop (clockwise = wave
/// jump, anti-clockwise = B-jump). Face load: the integral over the face's
/// height of the pressure half a spacing downstream of it (the particles
/// on the face's side, each carried hydrostatically). The run label (A-jump, wave jump,
/// B-jump, A-wave, B-wave), the fractions of time in each state and the
/// number of alternations go into the key-value metadata. The output is
/// written to a temporary file and renamed only when complete.
#[derive(Debug, Parser)]
#[command(name = "jump-probe", version, about, long_about)]
struct Cli {
    /// The particle frames of a run (parquet, written by sph-run).
    #[arg(value_name = "FRAMES.parquet")]
    frames: PathBuf,

    /// Where to write the probe table (parent directories are created).
    #[arg(short = 'o', long = "output", value_name = "PROBES.parquet")]
    output: PathBuf,

    /// Probe distances downstream of the time-averaged toe [m], comma-separated.
    #[arg(
        long,
        value_name = "D,...",
        value_delimiter = ',',
        default_value = "0.07,0.10,0.20,0.26,1.00",
        allow_negative_numbers = true
    )]
    distances: Vec<f64>,

    /// Leave out frames with t < SECONDS; lowered if fewer than half of the
    /// frames would remain.
    #[arg(long, value_name = "SECONDS", default_value_t = DEFAULT_SPIN_UP)]
    spin_up: f64,

    /// Take p, u, v from sph-run's time-averaged bed probes (RUN/bed.parquet:
    /// means over every step of each bed interval, 50 Hz by default), at the
    /// file's row times, instead of interpolating the particles of each
    /// frame, whose pressure carries acoustic noise.
    #[arg(long, value_name = "BED.parquet")]
    bed: Option<PathBuf>,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match real_main(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("jump-probe: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn real_main(cli: &Cli) -> Result<()> {
    if let Some(bed) = cli.bed.as_deref().filter(|b| jump_probe::is_same_file(b, &cli.output)) {
        anyhow::bail!(
            "the output {} is the --bed file; writing it would destroy the bed probes",
            bed.display()
        );
    }
    let options = Options {
        distances: cli.distances.clone(),
        spin_up: cli.spin_up,
        bed: cli.bed.as_deref().map(BedSeries::read).transpose()?,
    };
    let a = run(&cli.frames, &cli.output, &options)?;
    for note in &a.notes {
        eprintln!("jump-probe: note: {note}");
    }
    println!(
        "{}{}: {} of {} frames from t = {} s, mean toe x = {:.4} m, eta_up at x = {:.4} m, eta_down at x = {:.4} m",
        a.source.display(),
        a.case_name.as_ref().map(|n| format!(" ({n})")).unwrap_or_default(),
        a.frames,
        a.frames_total,
        a.spin_up,
        a.mean_toe_x,
        a.stations.eta_up,
        a.stations.eta_down
    );
    if let Some(s) = &a.summary {
        println!(
            "  run label {}: A-jump {:.1} %, wave jump {:.1} %, B-jump {:.1} %, {} alternations",
            s.label.as_str(),
            100.0 * s.fractions[0],
            100.0 * s.fractions[1],
            100.0 * s.fractions[2],
            s.alternations
        );
    }
    println!("wrote {}", cli.output.display());
    Ok(())
}
