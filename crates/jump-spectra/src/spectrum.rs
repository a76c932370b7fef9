//! Window, FFT and single-sided amplitude spectrum.
//!
//! For `N` uniformly spaced samples `x[n]` at spacing `dt` the record length
//! is `T = N dt` and the resolution `df = 1/T`; nothing is zero-padded.
//! [`amplitude_spectrum`] removes the mean, multiplies by the window `w[n]`,
//! takes the DFT `X[k]` (rustfft) and returns, for `k = 0 ..= floor(N/2)`,
//!
//! ```text
//! A[k] = c[k] |X[k]| / S,     S = sum_n w[n],
//! c[k] = 1 for k = 0 and, when N is even, for the Nyquist bin k = N/2,
//! c[k] = 2 otherwise (the negative-frequency half folded onto the positive).
//! ```
//!
//! Dividing by `S` rather than by `N` is the coherent-gain correction:
//! `S/N` is the window's coherent gain (1 for [`Window::Rectangular`],
//! exactly 1/2 for the periodic [`Window::Hann`]), so a sine of amplitude `A`
//! whose frequency falls on a bin gives `A[k] = A`, windowed or not. Between
//! bins the peak bin reads low (scalloping: at worst by 15 % for Hann, 36 %
//! for the rectangular window); [`crate::harmonics`] corrects the peaks it
//! reports for this with [`Window::response`].

use rustfft::num_complex::Complex;
use rustfft::FftPlanner;
use std::f64::consts::PI;

/// Taper applied to the de-meaned record before the FFT.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Window {
    /// Periodic (DFT-even) Hann: `w[n] = (1 - cos(2 pi n / N)) / 2`.
    /// Coherent gain exactly 1/2, main lobe +-2 bins, side lobes -31 dB.
    #[default]
    Hann,
    /// No taper (`w[n] = 1`); called `none` on the command line.
    Rectangular,
}

impl Window {
    /// Name used on the command line and in output metadata.
    pub fn name(self) -> &'static str {
        match self {
            Window::Hann => "hann",
            Window::Rectangular => "none",
        }
    }

    /// Parses a [`Window::name`].
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "hann" => Some(Window::Hann),
            "none" => Some(Window::Rectangular),
            _ => None,
        }
    }

    /// The `n` window coefficients.
    pub fn coefficients(self, n: usize) -> Vec<f64> {
        match self {
            Window::Rectangular => vec![1.0; n],
            Window::Hann => (0..n)
                .map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / n as f64).cos())
                .collect(),
        }
    }

    /// Coherent gain `sum(w) / n`: the factor by which the window scales a
    /// sine's DFT peak, and which [`amplitude_spectrum`] divides out.
    pub fn coherent_gain(self, n: usize) -> f64 {
        if n == 0 {
            return 1.0;
        }
        self.coefficients(n).iter().sum::<f64>() / n as f64
    }

    /// Half-width of the main lobe in bins (2 for Hann, 1 for rectangular).
    pub fn main_lobe_half_width(self) -> f64 {
        match self {
            Window::Hann => 2.0,
            Window::Rectangular => 1.0,
        }
    }

    /// Normalised amplitude response of the `n`-point window to a sine that
    /// lies `delta` bins away from the bin centre:
    /// `|sum_n w[n] exp(-2 pi i delta n / N)| / sum_n w[n]`, 1 at `delta = 0`.
    /// Computed by direct summation, so it is exact for finite `n`.
    pub fn response(self, n: usize, delta: f64) -> f64 {
        if delta == 0.0 || n == 0 {
            return 1.0;
        }
        let w = self.coefficients(n);
        let (mut re, mut im) = (0.0, 0.0);
        for (i, wi) in w.iter().enumerate() {
            let phase = -2.0 * PI * delta * i as f64 / n as f64;
            re += wi * phase.cos();
            im += wi * phase.sin();
        }
        (re * re + im * im).sqrt() / w.iter().sum::<f64>()
    }
}

/// A single-sided amplitude spectrum on the bins `k = 0 ..= floor(n/2)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Number of time samples it was computed from.
    pub n: usize,
    /// Sample spacing \[s\].
    pub dt: f64,
    /// Resolution `1 / (n dt)` \[Hz\].
    pub df: f64,
    /// Window that was applied.
    pub window: Window,
    /// `amplitude[k]` at frequency `k df` [signal units].
    pub amplitude: Vec<f64>,
}

impl Spectrum {
    /// Frequency of bin `k` \[Hz\].
    pub fn frequency(&self, k: usize) -> f64 {
        k as f64 * self.df
    }

    /// Number of bins (`floor(n/2) + 1`).
    pub fn len(&self) -> usize {
        self.amplitude.len()
    }

    /// True when there are no bins (never for `n >= 1`).
    pub fn is_empty(&self) -> bool {
        self.amplitude.is_empty()
    }
}

/// Mean of a slice (0 for an empty one).
pub fn mean(x: &[f64]) -> f64 {
    if x.is_empty() {
        0.0
    } else {
        x.iter().sum::<f64>() / x.len() as f64
    }
}

/// Root mean square of the de-meaned samples (population form, `1/N`).
pub fn rms_about_mean(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    let m = mean(x);
    (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / x.len() as f64).sqrt()
}

/// Single-sided amplitude spectrum of uniformly sampled `x` (spacing `dt`):
/// de-mean, window, FFT, fold (see the module documentation).
///
/// # Panics
/// If `x` is empty or `dt` is not positive.
pub fn amplitude_spectrum(x: &[f64], dt: f64, window: Window) -> Spectrum {
    assert!(!x.is_empty(), "amplitude_spectrum of an empty series");
    assert!(dt > 0.0, "amplitude_spectrum needs dt > 0");
    let n = x.len();
    let m = mean(x);
    let w = window.coefficients(n);
    let sum_w: f64 = w.iter().sum();
    let mut buf: Vec<Complex<f64>> = x
        .iter()
        .zip(&w)
        .map(|(v, wi)| Complex::new((v - m) * wi, 0.0))
        .collect();
    FftPlanner::new().plan_fft_forward(n).process(&mut buf);

    let bins = n / 2 + 1;
    let amplitude = (0..bins)
        .map(|k| {
            let nyquist = n.is_multiple_of(2) && k == n / 2;
            let fold = if k == 0 || nyquist { 1.0 } else { 2.0 };
            fold * buf[k].norm() / sum_w
        })
        .collect();
    Spectrum {
        n,
        dt,
        df: 1.0 / (n as f64 * dt),
        window,
        amplitude,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sine(n: usize, dt: f64, f: f64, a: f64, phase: f64) -> Vec<f64> {
        (0..n)
            .map(|i| a * (2.0 * PI * f * i as f64 * dt + phase).sin())
            .collect()
    }

    #[test]
    fn on_bin_sine_gives_its_amplitude_with_either_window() {
        let (n, dt) = (512, 0.05);
        let df = 1.0 / (n as f64 * dt);
        for window in [Window::Hann, Window::Rectangular] {
            let x = sine(n, dt, 17.0 * df, 0.3, 0.4);
            let s = amplitude_spectrum(&x, dt, window);
            assert_eq!(s.len(), 257);
            assert!((s.df - df).abs() < 1e-15);
            assert!((s.amplitude[17] - 0.3).abs() < 1e-12, "{window:?}");
            let peak = (1..s.len())
                .max_by(|&a, &b| s.amplitude[a].total_cmp(&s.amplitude[b]))
                .unwrap();
            assert_eq!(peak, 17);
        }
    }

    #[test]
    fn nyquist_and_dc_are_not_doubled() {
        let n = 64;
        // cos(pi n) alternates +-A: all of it sits in the Nyquist bin.
        let x: Vec<f64> = (0..n).map(|i| 2.0 + if i % 2 == 0 { 0.7 } else { -0.7 }).collect();
        for window in [Window::Hann, Window::Rectangular] {
            let s = amplitude_spectrum(&x, 1.0, window);
            assert!((s.amplitude[n / 2] - 0.7).abs() < 1e-12, "{window:?}");
            // The mean (2.0) is removed before the FFT.
            assert!(s.amplitude[0].abs() < 1e-12, "{window:?}");
        }
        // Odd n has no Nyquist bin: the last bin is an ordinary folded one.
        let s = amplitude_spectrum(&sine(63, 1.0, 31.0 / 63.0, 1.0, 0.0), 1.0, Window::Rectangular);
        assert_eq!(s.len(), 32);
        assert!((s.amplitude[31] - 1.0).abs() < 1e-9);
    }

    #[test]
    fn hann_coherent_gain_is_one_half() {
        for n in [4, 7, 100, 1001] {
            assert!((Window::Hann.coherent_gain(n) - 0.5).abs() < 1e-12, "{n}");
            assert_eq!(Window::Rectangular.coherent_gain(n), 1.0);
        }
    }

    #[test]
    fn response_matches_scalloping_of_a_half_bin_sine() {
        let (n, dt) = (1024, 0.1);
        let df = 1.0 / (n as f64 * dt);
        for window in [Window::Hann, Window::Rectangular] {
            let s = amplitude_spectrum(&sine(n, dt, 40.5 * df, 1.0, 0.0), dt, window);
            let r = window.response(n, 0.5);
            assert!((s.amplitude[40] - r).abs() < 5e-3, "{window:?}: {}", s.amplitude[40]);
        }
        // Textbook scalloping losses: 1.42 dB (Hann) and 3.92 dB (rectangular).
        assert!((Window::Hann.response(n, 0.5) - 0.8488).abs() < 1e-3);
        assert!((Window::Rectangular.response(n, 0.5) - std::f64::consts::FRAC_2_PI).abs() < 1e-5);
    }

    #[test]
    fn rms_and_mean() {
        let x = [1.0, 3.0, 1.0, 3.0];
        assert_eq!(mean(&x), 2.0);
        assert_eq!(rms_about_mean(&x), 1.0);
    }

    #[test]
    fn window_names_round_trip() {
        for w in [Window::Hann, Window::Rectangular] {
            assert_eq!(Window::from_name(w.name()), Some(w));
        }
        assert_eq!(Window::from_name("hamming"), None);
    }
}
