//! # jump-spectra
//!
//! Amplitude spectra, dominant frequency, harmonic ratios and p-u-v
//! correlations of the probe series of a hydraulic jump.
//!
//! Input: any `probes.parquet` long table with the columns `signal` utf8,
//! `d` f64 (nullable), `t` f64 \[s\], `value` f64 (DESIGN.md, "File
//! contracts"), written by jump-probe or by hand from laboratory data. A
//! series is one `(signal, d)`; signals it does not know are analysed like
//! the others, only the categorical `jump_type` is skipped.
//!
//! For every series:
//! 1. drop samples with `t < spin_up` (the `--spin-up` option, else the
//!    input's `spin_up` key-value metadata, else 0) — [`analysis`];
//! 2. check the sampling is uniform, else resample linearly onto the median
//!    spacing and say so — [`sampling`];
//! 3. remove the mean, apply the window (Hann by default, coherent gain
//!    divided out), FFT without zero-padding (resolution `df = 1/T`,
//!    `T = N dt`), fold into a single-sided amplitude spectrum in which a
//!    sine of amplitude `A` reads `A` — [`spectrum`];
//! 4. the dominant peak `peak_f` (log-parabolic interpolation) with its
//!    scalloping-corrected amplitude `A1`, and `A2/A1`, `A3/A1` from the
//!    largest bins within +-1.5 bins of `2 peak_f`, `3 peak_f` —
//!    [`harmonics`];
//! 5. `mean` and `rms` (of the de-meaned record).
//!
//! For every `d` with all of `p`, `u` and `v`: Pearson `r(p,u)`, `r(p,v)`,
//! `r(u,v)` on the time stamps they share after spin-up — [`correlation`].
//!
//! Output: `spectra.parquet` (`signal`, `d`, `f`, `amplitude`) and
//! `stats.parquet` (`quantity`, `signal`, `d`, `value`; correlation rows
//! have signal `"p,u"`, `"p,v"` or `"u,v"`), both with key-value metadata
//! (spin-up, window, df, source, per-series sampling), written atomically
//! — [`output`]. Reading and validation of the input — [`probes_io`].
//!
//! Entry points: [`run`] (file to files) and [`analyse`] (in memory).

pub mod analysis;
pub mod correlation;
pub mod error;
pub mod harmonics;
pub mod output;
pub mod probes_io;
pub mod sampling;
pub mod spectrum;

pub use analysis::{analyse, run, Analysis, CorrelationResult, Options, Report, SeriesResult, SpinUpSource};
pub use correlation::pearson;
pub use error::{Error, Result};
pub use harmonics::{Harmonics, Peak};
pub use output::{OutputPaths, Quantity, SPECTRA_FILE, STATS_FILE};
pub use probes_io::{read_probes, Probes, Series, SeriesKey};
pub use spectrum::{amplitude_spectrum, Spectrum, Window};

#[cfg(test)]
pub(crate) mod test_support;
