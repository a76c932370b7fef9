//! Dominant peak and harmonic ratios of an amplitude spectrum.
//!
//! **Dominant peak.** The bin `k >= 1` with the largest amplitude (DC
//! excluded; the first one on ties), among the bins at or below an optional
//! upper frequency (the search band; the harmonics are not limited by it). Its position is refined by fitting a
//! parabola through the *natural log* of the amplitudes of bins `k-1, k,
//! k+1` (Gaussian interpolation), which for the Hann window places a sine to
//! within 0.02 bin, against 0.1 bin for a parabola through the linear
//! amplitudes:
//!
//! ```text
//! delta = (ln A[k-1] - ln A[k+1]) / (2 (ln A[k-1] - 2 ln A[k] + ln A[k+1])),
//! peak_f = (k + delta) df,    |delta| <= 1/2.
//! ```
//!
//! `delta` is 0 when `k` is the last bin, a neighbour is zero, or the three
//! points do not form a maximum.
//!
//! **Peak amplitude.** The bin amplitude `A[k]` reads low when the sine
//! falls between bins (scalloping). The reported amplitude is
//! `A[k] / R(delta)`, with `R` the window's exact normalised response
//! [`Window::response`](crate::spectrum::Window::response): within 1 % of
//! the sine's amplitude for Hann wherever the frequency falls.
//!
//! **Harmonics.** `A2` and `A3` are the largest bins within +-1.5 bins of
//! `2 peak_f` and `3 peak_f`, refined and corrected in exactly the same way
//! (interpolation may use bins just outside the search window), so that
//! `A2/A1` and `A3/A1` do not depend on where each harmonic falls relative to
//! the bin grid. A window that lies wholly beyond the Nyquist frequency
//! gives no harmonic (`None`), and so does a window that reaches into the
//! main lobe of the fundamental (a record with only one or two cycles of the
//! dominant period): the largest bin there is the fundamental's own skirt,
//! and a ratio read from it (it came out as exactly 1.00 for a peak in bin
//! 1) says nothing about the wave's shape.

use crate::spectrum::Spectrum;

/// Half-width of the harmonic search window \[bins\].
pub const HARMONIC_SEARCH_BINS: f64 = 1.5;

/// A refined spectral peak.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// The bin with the largest amplitude.
    pub bin: usize,
    /// Interpolated offset from that bin \[bins\], in `[-0.5, 0.5]`.
    pub offset: f64,
    /// `(bin + offset) df` \[Hz\].
    pub frequency: f64,
    /// Scalloping-corrected amplitude [signal units].
    pub amplitude: f64,
}

/// Dominant peak with its second and third harmonics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Harmonics {
    pub fundamental: Peak,
    pub second: Option<Peak>,
    pub third: Option<Peak>,
}

impl Harmonics {
    /// `A2 / A1` (NaN when there is no second harmonic in range).
    pub fn ratio2(&self) -> f64 {
        self.ratio(self.second)
    }

    /// `A3 / A1` (NaN when there is no third harmonic in range).
    pub fn ratio3(&self) -> f64 {
        self.ratio(self.third)
    }

    fn ratio(&self, h: Option<Peak>) -> f64 {
        match h {
            Some(p) => p.amplitude / self.fundamental.amplitude,
            None => f64::NAN,
        }
    }

    /// True when the search window of the second harmonic reaches into the
    /// main lobe of the fundamental, i.e. the record holds too few cycles for
    /// the ratios to mean anything (both are then NaN, see [`harmonic_peak`]).
    pub fn overlaps_fundamental(&self, spectrum: &Spectrum) -> bool {
        window_overlaps_fundamental(spectrum, self.fundamental.frequency, 2)
    }
}

/// True when the search window of harmonic `h` starts inside the main lobe
/// of the fundamental at `fundamental_hz`.
fn window_overlaps_fundamental(spectrum: &Spectrum, fundamental_hz: f64, h: u32) -> bool {
    let m = fundamental_hz / spectrum.df;
    f64::from(h) * m - HARMONIC_SEARCH_BINS < m + spectrum.window.main_lobe_half_width()
}

/// Refines the peak at bin `k` (see the module documentation).
pub fn refine(spectrum: &Spectrum, k: usize) -> Peak {
    let a = &spectrum.amplitude;
    let mut offset = 0.0;
    if k >= 1 && k + 1 < a.len() && a[k - 1] > 0.0 && a[k] > 0.0 && a[k + 1] > 0.0 {
        let (l, c, r) = (a[k - 1].ln(), a[k].ln(), a[k + 1].ln());
        let curvature = l - 2.0 * c + r;
        if curvature < 0.0 {
            offset = (0.5 * (l - r) / curvature).clamp(-0.5, 0.5);
        }
    }
    let response = spectrum.window.response(spectrum.n, offset);
    Peak {
        bin: k,
        offset,
        frequency: (k as f64 + offset) * spectrum.df,
        amplitude: a[k] / response,
    }
}

/// The dominant peak at or below `max_hz` (`None`: up to Nyquist), or
/// `None` when the band has no bin above DC or is zero everywhere above DC.
pub fn dominant_peak(spectrum: &Spectrum, max_hz: Option<f64>) -> Option<Peak> {
    let mut hi = spectrum.len().checked_sub(1)?;
    if let Some(f) = max_hz {
        // Floor with a tolerance, so that a band edge on a bin keeps that bin.
        hi = hi.min((f / spectrum.df + 1e-9).floor() as usize);
    }
    let k = argmax(&spectrum.amplitude, 1, hi)?;
    (spectrum.amplitude[k] > 0.0).then(|| refine(spectrum, k))
}

/// The `h`-th harmonic of `fundamental_hz`: the largest bin within
/// +-[`HARMONIC_SEARCH_BINS`] of `h * fundamental_hz`, refined; `None` when
/// that window lies beyond the Nyquist frequency or reaches into the
/// fundamental's main lobe.
pub fn harmonic_peak(spectrum: &Spectrum, fundamental_hz: f64, h: u32) -> Option<Peak> {
    if window_overlaps_fundamental(spectrum, fundamental_hz, h) {
        return None;
    }
    let centre = f64::from(h) * fundamental_hz / spectrum.df;
    let lo = (centre - HARMONIC_SEARCH_BINS).ceil().max(1.0);
    let hi = (centre + HARMONIC_SEARCH_BINS).floor().min(spectrum.len() as f64 - 1.0);
    if hi < lo {
        return None;
    }
    let k = argmax(&spectrum.amplitude, lo as usize, hi as usize)?;
    Some(refine(spectrum, k))
}

/// Dominant peak (at or below `max_hz`) and its 2nd and 3rd harmonics.
pub fn harmonics(spectrum: &Spectrum, max_hz: Option<f64>) -> Option<Harmonics> {
    let fundamental = dominant_peak(spectrum, max_hz)?;
    Some(Harmonics {
        fundamental,
        second: harmonic_peak(spectrum, fundamental.frequency, 2),
        third: harmonic_peak(spectrum, fundamental.frequency, 3),
    })
}

/// Index of the largest value in `a[lo..=hi]`, the lowest index on ties.
fn argmax(a: &[f64], lo: usize, hi: usize) -> Option<usize> {
    if lo > hi || hi >= a.len() {
        return None;
    }
    let mut best = lo;
    for k in lo + 1..=hi {
        if a[k] > a[best] {
            best = k;
        }
    }
    Some(best)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::{amplitude_spectrum, Window};
    use proptest::prelude::*;
    use std::f64::consts::PI;

    /// `sum_i a_i sin(2 pi f_i t + phi_i)` sampled at `n` points.
    fn waves(n: usize, dt: f64, parts: &[(f64, f64, f64)]) -> Vec<f64> {
        (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                parts
                    .iter()
                    .map(|&(f, a, phi)| a * (2.0 * PI * f * t + phi).sin())
                    .sum()
            })
            .collect()
    }

    /// Refined peak of the local maximum nearest to `f`.
    fn peak_near(s: &Spectrum, f: f64) -> Peak {
        let centre = (f / s.df).round() as usize;
        let k = argmax(&s.amplitude, centre - 2, centre + 2).unwrap();
        refine(s, k)
    }

    #[test]
    fn sum_of_sines_recovers_frequencies_and_amplitudes() {
        // 200 s at 20 Hz: df = 0.005 Hz; none of the frequencies is on a bin.
        let (n, dt) = (4000, 0.05);
        let parts = [(0.1013, 0.05, 0.3), (0.3702, 0.02, 1.1), (1.2334, 0.01, 2.0)];
        let x = waves(n, dt, &parts);
        let s = amplitude_spectrum(&x, dt, Window::Hann);
        for &(f, a, _) in &parts {
            let p = peak_near(&s, f);
            assert!((p.frequency - f).abs() < s.df, "f {f}: got {}", p.frequency);
            assert!((p.amplitude - a).abs() < 0.02 * a, "A {a}: got {}", p.amplitude);
        }
        let dominant = dominant_peak(&s, None).unwrap();
        assert!((dominant.frequency - 0.1013).abs() < 0.1 * s.df);
        assert!((dominant.amplitude - 0.05).abs() < 0.01 * 0.05);
    }

    #[test]
    fn the_search_band_keeps_acoustic_noise_out_of_the_dominant_peak() {
        // A slow 0.1 Hz oscillation under a stronger 3.7 Hz tone (acoustic
        // noise of the weakly compressible fluid): the full band picks the
        // tone, a 0-2 Hz band the oscillation, whose harmonics are still
        // searched above the band edge.
        let (n, dt) = (4000, 0.02);
        let x = waves(n, dt, &[(0.1013, 0.01, 0.0), (0.2026, 0.002, 0.5), (3.71, 0.05, 1.0)]);
        let s = amplitude_spectrum(&x, dt, Window::Hann);
        assert!((dominant_peak(&s, None).unwrap().frequency - 3.71).abs() < s.df);
        let h = harmonics(&s, Some(2.0)).unwrap();
        assert!((h.fundamental.frequency - 0.1013).abs() < s.df);
        assert!((h.ratio2() - 0.2).abs() < 0.02 * 0.2, "A2/A1 {}", h.ratio2());
        // A band below the first bin holds no peak.
        assert!(dominant_peak(&s, Some(0.5 * s.df)).is_none());
    }

    #[test]
    fn log_parabola_beats_the_raw_bin() {
        // A sine 0.4 bin off: the raw bin reads 0.90 A, the refined peak within 1 %.
        let (n, dt) = (2048, 0.05);
        let df = 1.0 / (n as f64 * dt);
        let x = waves(n, dt, &[(50.4 * df, 1.0, 0.0)]);
        let s = amplitude_spectrum(&x, dt, Window::Hann);
        let p = dominant_peak(&s, None).unwrap();
        assert_eq!(p.bin, 50);
        assert!((p.offset - 0.4).abs() < 0.02, "{}", p.offset);
        assert!((s.amplitude[50] - 0.90).abs() < 0.01, "{}", s.amplitude[50]);
        assert!((p.amplitude - 1.0).abs() < 0.01, "{}", p.amplitude);
    }

    #[test]
    fn harmonic_ratios_of_a_nonlinear_wave() {
        // Ratios of the paper's T1 (downstream) and T2 (upstream) tables.
        let (n, dt) = (6000, 0.05);
        for &(r2, r3) in &[(0.18, 0.35), (0.017, 0.25), (0.105, 0.12)] {
            let (f, a1) = (0.1037, 0.04);
            let x = waves(n, dt, &[(f, a1, 0.0), (2.0 * f, r2 * a1, 0.7), (3.0 * f, r3 * a1, 1.9)]);
            let s = amplitude_spectrum(&x, dt, Window::Hann);
            let h = harmonics(&s, None).unwrap();
            assert!((h.fundamental.frequency - f).abs() < s.df);
            assert!((h.fundamental.amplitude - a1).abs() < 0.02 * a1);
            assert!((h.ratio2() - r2).abs() < 0.02 * r2, "A2/A1 {r2}: {}", h.ratio2());
            assert!((h.ratio3() - r3).abs() < 0.02 * r3, "A3/A1 {r3}: {}", h.ratio3());
            assert!(!h.overlaps_fundamental(&s));
        }
    }

    #[test]
    fn harmonics_beyond_nyquist_are_none() {
        // Fundamental at 0.4 fs: 2f and 3f lie above the Nyquist frequency.
        let (n, dt) = (1000, 1.0);
        let x = waves(n, dt, &[(0.4, 1.0, 0.0)]);
        let h = harmonics(&amplitude_spectrum(&x, dt, Window::Hann), None).unwrap();
        assert!(h.second.is_none() && h.third.is_none());
        assert!(h.ratio2().is_nan() && h.ratio3().is_nan());
    }

    #[test]
    fn zero_spectrum_has_no_peak() {
        let s = amplitude_spectrum(&[1.0; 16], 1.0, Window::Hann);
        assert!(dominant_peak(&s, None).is_none());
    }

    #[test]
    fn short_record_flags_overlap() {
        let (n, dt) = (64, 1.0);
        let x = waves(n, dt, &[(2.0 / 64.0, 1.0, 0.0)]);
        let s = amplitude_spectrum(&x, dt, Window::Hann);
        let h = harmonics(&s, None).unwrap();
        assert!(h.overlaps_fundamental(&s));
        // Two cycles in the record: 2 f sits at bin 4, inside the Hann main
        // lobe (bins 0..4) of the fundamental, so A2/A1 is NaN, not the
        // fundamental's skirt; 3 f at bin 6 clears it.
        assert!(h.second.is_none() && h.ratio2().is_nan());
        assert!(h.third.is_some());
    }

    #[test]
    fn a_peak_in_the_first_bin_has_no_harmonics() {
        // A slow drift over the record puts the dominant peak in bin 1; the
        // windows of 2 f and 3 f (bins 0.5..3.5 and 1.5..4.5) both overlap its
        // main lobe and used to return the lobe itself (A2/A1 = 1.00).
        let n = 512;
        let x: Vec<f64> = (0..n).map(|i| i as f64 / n as f64).collect();
        let s = amplitude_spectrum(&x, 1.0, Window::Hann);
        let h = harmonics(&s, None).unwrap();
        assert_eq!(h.fundamental.bin, 1);
        assert!(h.ratio2().is_nan() && h.ratio3().is_nan());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// Any single sine well inside (DC, Nyquist) is found within one bin
        /// and within 2 % of its amplitude.
        #[test]
        fn any_sine_is_found(
            n in 256usize..3000,
            bin in 8.0f64..100.0,
            amplitude in 1e-3f64..1e3,
            phase in 0.0f64..(2.0 * PI),
            mean in -10.0f64..10.0,
        ) {
            let dt = 0.02;
            let f = bin / (n as f64 * dt);
            let x: Vec<f64> = waves(n, dt, &[(f, amplitude, phase)])
                .into_iter()
                .map(|v| v + mean)
                .collect();
            let s = amplitude_spectrum(&x, dt, Window::Hann);
            let p = dominant_peak(&s, None).unwrap();
            prop_assert!((p.frequency - f).abs() < s.df);
            prop_assert!((p.amplitude - amplitude).abs() < 0.02 * amplitude);
        }
    }
}
