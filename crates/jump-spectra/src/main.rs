//! `jump-spectra PROBES.parquet -o DIR [--spin-up SECONDS] [--window hann|none] [--max-frequency HZ]`

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::{Parser, ValueEnum};
use jump_spectra::{run, Options, Window};

/// Amplitude spectra, dominant frequency, harmonic ratios and p-u-v
/// correlations of hydraulic-jump probe series.
///
/// Reads a probes.parquet long table (columns signal utf8, d f64 nullable,
/// t f64 in s, value f64), analyses every (signal, d) series except
/// jump_type, and writes DIR/spectra.parquet (signal, d, f in Hz, amplitude)
/// and DIR/stats.parquet (quantity, signal, d, value) with quantities
/// peak_f, A1, A2/A1, A3/A1, mean, rms per series and r(p,u), r(p,v),
/// r(u,v) (signal "p,u", "p,v", "u,v") per station with p, u and v.
///
/// Each series: samples before the spin-up are dropped; non-uniform
/// sampling is resampled linearly at the median spacing (noted on stderr);
/// the mean is removed, the window applied, and the FFT taken without
/// zero-padding, so the resolution is df = 1/T for a record of length T.
/// The single-sided amplitude spectrum is normalised by the window's sum
/// (coherent-gain correction): a sine of amplitude A on a bin reads A.
/// peak_f is refined by a parabola through the log amplitudes; A1, A2, A3
/// are corrected for scalloping. Both files are written to DIR/.NAME.tmp
/// first and renamed only when complete.
#[derive(Debug, Parser)]
#[command(name = "jump-spectra", version, about, long_about)]
struct Cli {
    /// The probes table to analyse (parquet).
    #[arg(value_name = "PROBES.parquet")]
    probes: PathBuf,

    /// Directory for spectra.parquet and stats.parquet (created if missing).
    #[arg(short = 'o', long = "out-dir", value_name = "DIR")]
    out_dir: PathBuf,

    /// Leave out samples with t < SECONDS. Default: the input's `spin_up`
    /// key-value metadata if present, else 0.
    #[arg(long, value_name = "SECONDS")]
    spin_up: Option<f64>,

    /// Taper applied before the FFT: `hann` (periodic Hann, coherent gain
    /// 1/2 divided out) or `none` (rectangular).
    #[arg(long, value_enum, default_value_t = WindowArg::Hann)]
    window: WindowArg,

    /// Search the dominant peak (peak_f, A1) at or below HZ only; the
    /// spectra are written in full and A2, A3 may lie above HZ. Default:
    /// up to the Nyquist frequency. The paper's spectra span 0-2 Hz; a
    /// weakly compressible channel's bed pressure is acoustic noise above
    /// that, which a limit of 2 keeps out of peak_f.
    #[arg(long, value_name = "HZ")]
    max_frequency: Option<f64>,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum WindowArg {
    Hann,
    None,
}

impl From<WindowArg> for Window {
    fn from(w: WindowArg) -> Self {
        match w {
            WindowArg::Hann => Window::Hann,
            WindowArg::None => Window::Rectangular,
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match real_main(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("jump-spectra: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn real_main(cli: &Cli) -> Result<()> {
    let options = Options {
        spin_up: cli.spin_up,
        window: cli.window.into(),
        max_frequency: cli.max_frequency,
    };
    let report = run(&cli.probes, &cli.out_dir, &options)?;
    let a = &report.analysis;
    for note in &a.notes {
        eprintln!("jump-spectra: note: {note}");
    }
    println!(
        "{}: spin-up {} s ({}), window {}",
        a.source.display(),
        a.spin_up,
        a.spin_up_source.describe(),
        a.window.name()
    );
    for s in &a.series {
        let (peak_f, a1) = s
            .harmonics
            .map_or((f64::NAN, 0.0), |h| (h.fundamental.frequency, h.fundamental.amplitude));
        println!(
            "  {}: {} samples, T = {} s, df = {} Hz, peak_f = {} Hz, A1 = {}",
            s.key,
            s.spectrum.n,
            sig(s.spectrum.n as f64 * s.spectrum.dt),
            sig(s.spectrum.df),
            sig(peak_f),
            sig(a1)
        );
    }
    for c in &a.correlations {
        let r = |x: Option<f64>| x.map_or("NaN".to_string(), |v| format!("{v:.3}"));
        let d = c.d.map_or("no d".to_string(), |d| format!("d = {d} m"));
        println!(
            "  r at {d}: p-u {}, p-v {}, u-v {} ({} samples)",
            r(c.r_pu),
            r(c.r_pv),
            r(c.r_uv),
            c.samples
        );
    }
    println!(
        "wrote {} and {}",
        report.outputs.spectra.display(),
        report.outputs.stats.display()
    );
    Ok(())
}

/// `x` with six significant digits, without an exponent for ordinary sizes.
fn sig(x: f64) -> String {
    if !x.is_finite() || x == 0.0 {
        return format!("{x}");
    }
    let magnitude = x.abs().log10().floor();
    if !(-4.0..9.0).contains(&magnitude) {
        return format!("{x:.5e}");
    }
    let decimals = (5.0 - magnitude).max(0.0) as usize;
    format!("{x:.decimals$}")
}
