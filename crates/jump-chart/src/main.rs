//! `jump-chart`: the study's SVG figures and the paper report.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{bail, Result};
use clap::{Parser, Subcommand};

/// SVG figures for the SPH hydraulic-jump study (De Padova, Mossa &
/// Sibilla 2017) and the report beside the paper's numbers.
#[derive(Parser, Debug)]
#[command(name = "jump-chart", version, about, long_about)]
struct Args {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// One log-log figure of error against wall time per validation case.
    Validation {
        /// reports/validation/summary.csv
        summary: PathBuf,
        /// Output folder.
        #[arg(short, long)]
        out: PathBuf,
    },
    /// Fig. 15: regime chart yt/y1 against F1 with the A-jump and B-jump
    /// momentum limits at s/y1 = 0.9 and the seven tests of Table 1 marked
    /// by observed type (filled) and simulated type (open, from the
    /// `run_label` metadata of runs/<case>/probes.parquet).
    Regime {
        /// Runs folders holding <case>/probes.parquet (T1..T7), or case
        /// folders themselves. Without any, only the observed types are drawn.
        #[arg(long, value_name = "DIR", num_args = 1..)]
        runs: Vec<PathBuf>,
        /// Output SVG.
        #[arg(short, long, value_name = "OUT.svg")]
        out: PathBuf,
    },
    /// The jump type against the tailwater: runs of a test at several
    /// tailwater depths (`make tailwater-sweep`), each run's shares of
    /// A-jump, wave-jump and B-jump frames against yt/y1, one panel per
    /// case, with Table 1's tailwater and the momentum balance's marks
    /// (k = 0, a pool to the step's edge, the B-jump and A-jump limits).
    /// A second figure, every case on one axis: the B-jump share against
    /// the face load the balance needs at each run's tailwater. Writes
    /// DIR/sweep.svg, DIR/sweep_load.svg and DIR/sweep.csv and prints the table.
    Sweep {
        /// Run folders (with run.json and probes.parquet), or folders of them.
        #[arg(long, value_name = "DIR", num_args = 1.., required = true)]
        runs: Vec<PathBuf>,
        /// Output folder.
        #[arg(short, long, value_name = "DIR")]
        out: PathBuf,
    },
    /// Time series of one run's probes: bed pressure (Figs 16, 18) and u, v
    /// 0.01 m above the bed (Figs 20-23), one panel per station; surface
    /// elevation up- and downstream; toe position; jump type per frame; the
    /// roller's circulation beside the drop and the drop face's load.
    /// Writes pressure.svg, velocity_u.svg, velocity_v.svg, elevation.svg,
    /// toe.svg, jump_type.svg and drop.svg into DIR, each when its signals
    /// exist (with --title naming a test, drop.svg also draws the face load
    /// its momentum balance needs).
    Series {
        /// probes.parquet (signal utf8, d f64 nullable, t f64 [s], value f64).
        #[arg(value_name = "PROBES.parquet")]
        probes: PathBuf,
        /// Output folder.
        #[arg(short, long, value_name = "DIR")]
        out: PathBuf,
        /// Prefix of every figure title, e.g. the test name T1.
        #[arg(long, value_name = "TITLE")]
        title: Option<String>,
        /// Stations to draw [m], comma-separated; each must be in the file.
        /// Default: the paper's 0.07, 0.10, 0.20 and 1.00 where present, else all.
        #[arg(long = "d", value_name = "METRES", value_delimiter = ',')]
        stations: Option<Vec<f64>>,
    },
    /// Amplitude spectra of one run on a 0-2 Hz axis with the dominant peak
    /// marked: surface elevation up- and downstream (Figs 13, 14), bed
    /// pressure per station (Figs 17, 19); and r(p,u), r(p,v), r(u,v)
    /// against d (Figs 24, 25). Writes elevation_spectra.svg,
    /// pressure_spectra.svg and correlation.svg into DIR.
    Spectra {
        /// spectra.parquet (signal, d, f [Hz], amplitude).
        #[arg(value_name = "SPECTRA.parquet")]
        spectra: PathBuf,
        /// stats.parquet (quantity, signal, d, value).
        #[arg(value_name = "STATS.parquet")]
        stats: PathBuf,
        /// Output folder.
        #[arg(short, long, value_name = "DIR")]
        out: PathBuf,
        /// Prefix of every figure title, e.g. the test name T1.
        #[arg(long, value_name = "TITLE")]
        title: Option<String>,
        /// Pressure stations to draw [m], comma-separated; each must be in
        /// the file. Default: the paper's 0.07, 0.10, 0.20 and 1.00 where
        /// present, else all.
        #[arg(long = "d", value_name = "METRES", value_delimiter = ',')]
        stations: Option<Vec<f64>>,
    },
    /// The resolution study (T1-dx015, T1, T1-dx005 under RUNS): each run's
    /// relative error in the face load (against T1's momentum balance) and
    /// the tailwater depth (against Table 1's yt), against its cost (fluid
    /// particles x steps; each point labelled with its wall time). Prints
    /// the points. Refused with fewer than two of the three runs.
    Resolution {
        /// The runs folder (RUNS/<case>/run.json and stats.parquet).
        #[arg(long, value_name = "DIR", default_value = "runs")]
        runs: PathBuf,
        /// Output SVG.
        #[arg(short, long, value_name = "OUT.svg")]
        out: PathBuf,
    },
    /// Spectra of several runs overlaid, one signal at one station, 0-2 Hz
    /// (Fig. 9: T1a against T1b at 26 cm; the resolution study).
    Compare {
        /// A run's legend label and its spectra.parquet; give it once per run.
        #[arg(long = "label", num_args = 2, value_names = ["NAME", "SPECTRA.parquet"], required = true,
              action = clap::ArgAction::Append)]
        label: Vec<String>,
        /// Signal to compare (p, u, v, eta_up, eta_down, toe_x).
        #[arg(long, default_value = "p")]
        signal: String,
        /// Station [m]; leave out for signals without one (eta_up, eta_down, toe_x).
        #[arg(long = "d", value_name = "METRES")]
        d: Option<f64>,
        /// Figure title. Default: "amplitude spectra of SIGNAL at d = .. cm: NAME, NAME".
        #[arg(long)]
        title: Option<String>,
        /// Output SVG.
        #[arg(short, long, value_name = "OUT.svg")]
        out: PathBuf,
    },
    /// Vorticity snapshots (Figs 5-8, 10-12): the particles of the frame
    /// nearest each requested time, coloured by vorticity on a fixed
    /// symmetric scale (blue clockwise, negative), with a colour bar, the
    /// walls from the frames metadata key `geometry`, x and y at equal
    /// scale. Writes DIR/vorticity_t<T>s.svg per time.
    Snapshots {
        /// frames.parquet (t, x, y, vort are read).
        #[arg(value_name = "FRAMES.parquet")]
        frames: PathBuf,
        /// Times [s], comma-separated; the nearest frame of each is drawn.
        #[arg(long, value_name = "SECONDS", value_delimiter = ',', required = true)]
        times: Vec<f64>,
        /// Output folder.
        #[arg(short, long, value_name = "DIR")]
        out: PathBuf,
        /// Half-range of the colour scale [1/s]; the same for every snapshot.
        #[arg(long, value_name = "PER_SECOND", default_value_t = jump_chart::snapshots::DEFAULT_RANGE)]
        vort_range: f64,
        /// Prefix of every figure title, e.g. the test name T1a.
        #[arg(long, value_name = "TITLE")]
        title: Option<String>,
    },
    /// The paper report: OUT/results.csv (quantity, test, paper, project)
    /// and OUT/REPORT.md with every number of DIGEST.md "Results to
    /// reproduce" beside the project's, the runs' wall time and particle
    /// count, the validation ladder, and the SVGs found under OUT. Reads
    /// RUNS/<case>/run.json, probes.parquet (metadata) and stats.parquet for
    /// T1..T7, T1a, T1b, T1-dx015, T1-dx005 (T1 is T1a); a missing case or
    /// file shows as "not run" and never fails the report.
    Report {
        /// The runs folder (runs/<case>/...).
        #[arg(long, value_name = "DIR", default_value = "runs")]
        runs: PathBuf,
        /// The validation ladder's summary.csv (absent: "not run").
        #[arg(long, value_name = "CSV", default_value = "reports/validation/summary.csv")]
        validation: PathBuf,
        /// Output folder (and where the figures are looked for).
        #[arg(short, long, value_name = "DIR", default_value = "reports/paper")]
        out: PathBuf,
    },
}

fn main() -> ExitCode {
    match real_main(Args::parse().command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("jump-chart: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn real_main(command: Command) -> Result<()> {
    match command {
        Command::Validation { summary, out } => {
            let rows = jump_chart::read_summary(&summary)?;
            for path in jump_chart::write_validation_figures(&rows, &out)? {
                eprintln!("wrote {}", path.display());
            }
        }
        Command::Regime { runs, out } => {
            if let Some(dir) = runs.iter().find(|d| !d.is_dir()) {
                bail!("{}: --runs: no such folder", dir.display());
            }
            let names: Vec<&str> = jump_chart::paper::TESTS.iter().map(|t| t.name).collect();
            let simulated = jump_chart::runs::simulated_types(&runs, &names)?;
            let svg = jump_chart::regime::regime_svg(&jump_chart::regime::chart_tests(&simulated))?;
            wrote(jump_chart::svg::write_svg(&out, &svg)?);
        }
        Command::Sweep { runs, out } => {
            if let Some(dir) = runs.iter().find(|d| !d.is_dir()) {
                bail!("{}: --runs: no such folder", dir.display());
            }
            let points = jump_chart::sweep::read_sweep(&runs)?;
            if points.is_empty() {
                bail!("--runs: no run folder with both run.json and probes.parquet");
            }
            let csv = jump_chart::sweep::sweep_csv(&points);
            print!("{csv}");
            wrote(jump_chart::svg::write_svg(
                &out.join("sweep.svg"),
                &jump_chart::sweep::sweep_svg(&points)?,
            )?);
            wrote(jump_chart::svg::write_svg(
                &out.join("sweep_load.svg"),
                &jump_chart::sweep::load_svg(&points)?,
            )?);
            wrote(jump_chart::svg::write_atomic(&out.join("sweep.csv"), &csv)?);
        }
        Command::Resolution { runs, out } => {
            if !runs.is_dir() {
                bail!("{}: --runs: no such folder", runs.display());
            }
            let points = jump_chart::resolution::load_points(&runs)?;
            if points.len() < 2 {
                bail!(
                    "{}: {} of {} have a run.json with spacing, fluid_particles and steps: a resolution study needs two",
                    runs.display(),
                    points.len(),
                    jump_chart::resolution::RESOLUTION_CASES.join(", ")
                );
            }
            for p in &points {
                let pct = |e: Option<f64>| e.map_or_else(|| "n/a".to_string(), |e| format!("{:.2} %", 100.0 * e));
                eprintln!(
                    "{}: spacing {} m, cost {:.3e} particle-steps, wall {:.0} s; face load error {}, tailwater error {}",
                    p.case,
                    p.spacing,
                    p.cost,
                    p.wall_s,
                    pct(p.errors[0]),
                    pct(p.errors[1])
                );
            }
            let svg = jump_chart::resolution::error_against_cost_svg(&points)?;
            wrote(jump_chart::svg::write_svg(&out, &svg)?);
        }
        Command::Series {
            probes,
            out,
            title,
            stations,
        } => {
            let probes = jump_chart::probes::read_probes(&probes)?;
            for path in jump_chart::series::write_series_figures(&probes, &out, title.as_deref(), stations.as_deref())?
            {
                wrote(path);
            }
        }
        Command::Spectra {
            spectra,
            stats,
            out,
            title,
            stations,
        } => {
            let spectra = jump_chart::analysis_tables::read_spectra(&spectra)?;
            let stats = jump_chart::analysis_tables::read_stats(&stats)?;
            for path in jump_chart::spectra::write_spectra_figures(
                &spectra,
                &stats,
                &out,
                title.as_deref(),
                stations.as_deref(),
            )? {
                wrote(path);
            }
        }
        Command::Compare {
            label,
            signal,
            d,
            title,
            out,
        } => {
            let runs: Vec<(String, PathBuf)> = label
                .chunks(2)
                .map(|pair| (pair[0].clone(), PathBuf::from(&pair[1])))
                .collect();
            let loaded = jump_chart::compare::load_runs(&runs, &signal, d)?;
            let names: Vec<&str> = runs.iter().map(|(l, _)| l.as_str()).collect();
            let title = title.unwrap_or_else(|| jump_chart::compare::default_title(&signal, d, &names));
            let svg = jump_chart::compare::compare_svg(&title, &signal, &loaded)?;
            wrote(jump_chart::svg::write_svg(&out, &svg)?);
        }
        Command::Snapshots {
            frames,
            times,
            out,
            vort_range,
            title,
        } => {
            if !(vort_range.is_finite() && vort_range > 0.0) {
                bail!("invalid option: --vort-range must be a positive number of 1/s, not {vort_range}");
            }
            let snapshots = jump_chart::frames::read_snapshots(&frames, &times)?;
            let geometry = jump_chart::snapshots::frames_geometry(&snapshots)?.unwrap_or_else(|| {
                eprintln!(
                    "jump-chart: note: {}: no `geometry` key-value metadata, walls not drawn",
                    frames.display()
                );
                Default::default()
            });
            for s in &snapshots.snapshots {
                if (s.t - s.requested).abs() > 1e-9 {
                    eprintln!(
                        "jump-chart: note: t = {} s: nearest frame is t = {} s",
                        s.requested, s.t
                    );
                }
            }
            let prefix = title.as_deref();
            for path in jump_chart::snapshots::write_snapshots(&snapshots, &geometry, &out, prefix, vort_range)? {
                wrote(path);
            }
        }
        Command::Report { runs, validation, out } => {
            if !runs.is_dir() {
                bail!("{}: --runs: no such folder", runs.display());
            }
            let command = format!(
                "jump-chart report --runs {} --validation {} -o {}",
                runs.display(),
                validation.display(),
                out.display()
            );
            let paths = jump_chart::report::write_report(&runs, &validation, &out, &command)?;
            wrote(paths.results);
            wrote(paths.report);
        }
    }
    Ok(())
}

fn wrote(path: PathBuf) {
    eprintln!("wrote {}", path.display());
}
