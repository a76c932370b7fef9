//! Fig. 15: the regime chart, yt/y1 against F1, with the momentum limits
//! of a jump at an abrupt drop (REFERENCES.md, "Jump at an abrupt drop:
//! momentum limits") and the seven tests marked by observed and simulated type.
//!
//! With Y = yt/y1 and S = s/y1:
//! - A-jump limit: F1^2 = Y ((Y - S)^2 - 1) / (2 (Y - 1));
//! - B-jump limit: 2 F1^2 (1 - 1/Y) = Y^2 - 1 - k S (2 + S), k = 1 for the
//!   maximum-plunging B-jump, k = 1/2 for the minimum B-jump.
//!
//! Each limit is solved for Y at given F1 by bisection on a bracket where
//! the residual changes sign once.

use plotters::element::{Drawable, PointCollection};
use plotters::prelude::*;
use plotters_backend::{BackendCoord, DrawingErrorKind};

use crate::error::Result;
use crate::paper::{JumpType, TESTS};
use crate::svg::{draw_axes, draw_legend, render, DrawResult, COLOURS};

/// Relative drop at which the chart's limit curves are drawn.
pub const CHART_RELATIVE_DROP: f64 = 0.9;
/// Upper end of every bracket of Y.
const Y_MAX: f64 = 100.0;

/// Root of `f` in `[lo, hi]` by bisection, `None` without a sign change.
pub fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> Option<f64> {
    let (mut f_lo, f_hi) = (f(lo), f(hi));
    if !(f_lo.is_finite() && f_hi.is_finite()) || f_lo.signum() == f_hi.signum() {
        return None;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        let f_mid = f(mid);
        if f_mid == 0.0 || hi - lo < 1e-12 {
            return Some(mid);
        }
        if f_mid.signum() == f_lo.signum() {
            (lo, f_lo) = (mid, f_mid);
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

/// Tailwater ratio Y of the A-jump limit at inflow Froude number `f1` and
/// relative drop `s`. For Y <= 1 + S the right side is not positive, above
/// it rises monotonically, so the bracket is (1 + S, Y_MAX).
pub fn a_jump_limit(f1: f64, s: f64) -> Option<f64> {
    let residual = |y: f64| y * ((y - s).powi(2) - 1.0) / (2.0 * (y - 1.0)) - f1 * f1;
    bisect(residual, (1.0 + s).max(1.0) + 1e-9, Y_MAX)
}

/// Tailwater ratio Y of the B-jump limit with face-load factor `k`. The
/// residual Y^2 - 1 - kS(2+S) - 2F1^2(1 - 1/Y) is negative just above
/// Y = 1 (for F1 > 1) and has a single minimum, so there is one root above
/// 1; at k = 0, Y = 1 is a root as well (no jump). The bracket starts just
/// above it, so k = 0 gives Belanger's conjugate (sqrt(1 + 8 F1^2) - 1) / 2.
pub fn b_jump_limit(f1: f64, s: f64, k: f64) -> Option<f64> {
    let residual = |y: f64| y * y - 1.0 - k * s * (2.0 + s) - 2.0 * f1 * f1 * (1.0 - 1.0 / y);
    bisect(residual, 1.0 + 1e-9, Y_MAX)
}

/// Face-load factor k that the momentum balance needs for a jump at
/// (F1, Y) over a relative drop S: the force of the step face in units of
/// the B-jump limit's hydrostatic load from the upstream surface,
/// k = (Y^2 - 1 - 2 F1^2 (1 - 1/Y)) / (S (2 + S)). k = 1 on the B-jump
/// limit, [`a_jump_face_load`] on the A-jump limit.
pub fn face_load_needed(f1: f64, s: f64, y: f64) -> f64 {
    (y * y - 1.0 - 2.0 * f1 * f1 * (1.0 - 1.0 / y)) / (s * (2.0 + s))
}

/// The face-load factor of the A-jump limit at tailwater ratio Y: the face
/// loaded hydrostatically from the tailwater surface, S (2Y - S) / 2,
/// against the B limit's S (2 + S) / 2.
pub fn a_jump_face_load(s: f64, y: f64) -> f64 {
    (2.0 * y - s) / (2.0 + s)
}

/// A test placed on the chart.
#[derive(Debug, Clone, PartialEq)]
pub struct ChartTest {
    pub name: String,
    pub f1: f64,
    pub tailwater_ratio: f64,
    pub observed: JumpType,
    /// From the run's probes metadata; `None` when not run.
    pub simulated: Option<JumpType>,
}

/// The seven tests of Table 1 with the simulated types found (by test name).
pub fn chart_tests(simulated: &[(String, JumpType)]) -> Vec<ChartTest> {
    TESTS
        .iter()
        .map(|t| ChartTest {
            name: t.name.to_string(),
            f1: t.froude(),
            tailwater_ratio: t.tailwater_ratio(),
            observed: t.observed_type(),
            simulated: simulated.iter().find(|(n, _)| n == t.name).map(|(_, j)| j.clone()),
        })
        .collect()
}

/// Title of the regime chart.
pub const TITLE: &str = "Regime chart at an abrupt drop, s/y1 = 0.9 (Fig. 15)";
/// Axis descriptions.
pub const X_DESC: &str = "inflow Froude number F1 [-]";
pub const Y_DESC: &str = "tailwater ratio yt/y1 [-]";
/// Colour of the observed markers.
pub const OBSERVED_COLOUR: RGBColor = RGBColor(40, 40, 40);
/// Colour of the simulated markers.
pub const SIMULATED_COLOUR: RGBColor = RGBColor(214, 39, 40);

/// Draws the regime chart as SVG text.
pub fn regime_svg(tests: &[ChartTest]) -> Result<String> {
    render(TITLE, (900, 640), |area| draw(area, tests))
}

fn curve(limit: impl Fn(f64) -> Option<f64>) -> Vec<(f64, f64)> {
    (0..=200)
        .map(|i| 2.5 + 2.0 * f64::from(i) / 200.0)
        .filter_map(|f1| limit(f1).map(|y| (f1, y)))
        .filter(|&(_, y)| (3.0..=7.0).contains(&y))
        .collect()
}

fn draw(area: &crate::svg::Area, tests: &[ChartTest]) -> DrawResult {
    let mut chart = ChartBuilder::on(area)
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(64)
        .build_cartesian_2d(2.5..4.5, 3.0..7.0)?;
    draw_axes(&mut chart, X_DESC, Y_DESC)?;

    let s = CHART_RELATIVE_DROP;
    let (a_colour, b_colour) = (COLOURS[0], COLOURS[2]);
    chart
        .draw_series(LineSeries::new(curve(|f| a_jump_limit(f, s)), a_colour.stroke_width(2)))?
        .label("A-jump limit")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], a_colour.stroke_width(2)));
    chart
        .draw_series(LineSeries::new(
            curve(|f| b_jump_limit(f, s, 1.0)),
            b_colour.stroke_width(2),
        ))?
        .label("B-jump limit (k = 1)")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], b_colour.stroke_width(2)));
    chart
        .draw_series(DashedLineSeries::new(
            curve(|f| b_jump_limit(f, s, 0.5)),
            6,
            4,
            b_colour.stroke_width(2),
        ))?
        .label("minimum B-jump limit (k = 1/2)")
        .legend(move |(x, y)| {
            EmptyElement::at((x, y))
                + PathElement::new(vec![(0, 0), (7, 0)], b_colour.stroke_width(2))
                + PathElement::new(vec![(12, 0), (20, 0)], b_colour.stroke_width(2))
        });

    for kind in JumpType::KNOWN {
        let observed: Vec<&ChartTest> = tests.iter().filter(|t| t.observed == kind).collect();
        if !observed.is_empty() {
            let k = kind.clone();
            chart
                .draw_series(
                    observed
                        .iter()
                        .map(|t| marker(&kind, (t.f1, t.tailwater_ratio), 6, OBSERVED_COLOUR.filled(), true)),
                )?
                .label(format!("observed: {kind}"))
                .legend(move |c| marker(&k, c, 6, OBSERVED_COLOUR.filled(), true));
        }
        let simulated: Vec<&ChartTest> = tests.iter().filter(|t| t.simulated.as_ref() == Some(&kind)).collect();
        if !simulated.is_empty() {
            let k = kind.clone();
            chart
                .draw_series(simulated.iter().map(|t| {
                    marker(
                        &kind,
                        (t.f1, t.tailwater_ratio),
                        11,
                        SIMULATED_COLOUR.stroke_width(2),
                        false,
                    )
                }))?
                .label(format!("simulated: {kind}"))
                .legend(move |c| marker(&k, c, 8, SIMULATED_COLOUR.stroke_width(2), false));
        }
    }
    // Simulated labels this chart has no shape for: crosses, named in the legend.
    let others: Vec<&ChartTest> = tests
        .iter()
        .filter(|t| matches!(t.simulated, Some(JumpType::Other(_))))
        .collect();
    if !others.is_empty() {
        let names: Vec<String> = others
            .iter()
            .map(|t| format!("{} {}", t.name, t.simulated.as_ref().map_or("", |k| k.name())))
            .collect();
        let other = JumpType::Other(String::new());
        chart
            .draw_series(others.iter().map(|t| {
                marker(
                    &other,
                    (t.f1, t.tailwater_ratio),
                    11,
                    SIMULATED_COLOUR.stroke_width(2),
                    false,
                )
            }))?
            .label(format!("simulated, other: {}", names.join(", ")))
            .legend(move |c| {
                marker(
                    &JumpType::Other(String::new()),
                    c,
                    8,
                    SIMULATED_COLOUR.stroke_width(2),
                    false,
                )
            });
    }
    chart.draw_series(tests.iter().map(|t| {
        EmptyElement::at((t.f1, t.tailwater_ratio))
            + Text::new(t.name.clone(), (10, -18), ("sans-serif", 14).into_font())
    }))?;
    draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
    Ok(())
}

/// A marker of the shape of a jump type, drawn at one point: A-jump
/// circle, A-wave triangle up, wave jump diamond, B-wave triangle down,
/// B-jump square, any other label a cross.
struct Marker<C> {
    at: C,
    kind: JumpType,
    /// Half-width [px].
    size: i32,
    style: ShapeStyle,
    filled: bool,
}

fn marker<C>(kind: &JumpType, at: C, size: i32, style: ShapeStyle, filled: bool) -> Marker<C> {
    Marker {
        at,
        kind: kind.clone(),
        size,
        style,
        filled,
    }
}

impl<'a, C> PointCollection<'a, C> for &'a Marker<C> {
    type Point = &'a C;
    type IntoIter = std::iter::Once<&'a C>;
    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.at)
    }
}

impl<C, DB: DrawingBackend> Drawable<DB> for Marker<C> {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        mut points: I,
        backend: &mut DB,
        _: (u32, u32),
    ) -> std::result::Result<(), DrawingErrorKind<DB::ErrorType>> {
        let Some((x, y)) = points.next() else {
            return Ok(());
        };
        let s = self.size;
        let vertices: Vec<(i32, i32)> = match self.kind {
            JumpType::AJump => return backend.draw_circle((x, y), s as u32, &self.style, self.filled),
            JumpType::AWave => vec![(0, -s), (s, s * 3 / 4), (-s, s * 3 / 4)],
            JumpType::WaveJump => vec![(0, -s), (s, 0), (0, s), (-s, 0)],
            JumpType::BWave => vec![(0, s), (s, -s * 3 / 4), (-s, -s * 3 / 4)],
            JumpType::BJump => vec![(-s, -s), (s, -s), (s, s), (-s, s)],
            JumpType::Other(_) => {
                backend.draw_line((x - s, y - s), (x + s, y + s), &self.style)?;
                return backend.draw_line((x - s, y + s), (x + s, y - s), &self.style);
            }
        };
        let mut shifted: Vec<(i32, i32)> = vertices.iter().map(|(dx, dy)| (x + dx, y + dy)).collect();
        if self.filled {
            backend.fill_polygon(shifted, &self.style)
        } else {
            shifted.push(shifted[0]);
            backend.draw_path(shifted, &self.style)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::Svg;

    /// DIGEST.md: at F1 = 3, S = 0.9 the minimum B-jump, B-jump and A-jump
    /// limits are about 3.97, 4.16 and 4.81.
    #[test]
    fn limits_at_f1_3_match_the_references() {
        let near = |a: Option<f64>, b: f64| (a.unwrap() - b).abs() < 0.01;
        assert!(
            near(b_jump_limit(3.0, 0.9, 0.5), 3.97),
            "{:?}",
            b_jump_limit(3.0, 0.9, 0.5)
        );
        assert!(
            near(b_jump_limit(3.0, 0.9, 1.0), 4.16),
            "{:?}",
            b_jump_limit(3.0, 0.9, 1.0)
        );
        assert!(near(a_jump_limit(3.0, 0.9), 4.81), "{:?}", a_jump_limit(3.0, 0.9));
    }

    /// DIGEST.md's table of the limits at each test's own F1 and s/y1.
    #[test]
    fn limits_of_the_seven_tests_match_the_digest_table() {
        let table = [
            ("T1", 3.29, 0.91, 4.54, 5.22),
            ("T2", 3.00, 0.86, 4.14, 4.77),
            ("T3", 3.20, 0.92, 4.42, 5.10),
            ("T4", 3.77, 1.02, 5.19, 5.98),
            ("T5", 3.65, 1.00, 5.03, 5.80),
            ("T6", 2.94, 0.85, 4.05, 4.66),
            ("T7", 3.50, 0.94, 4.82, 5.54),
        ];
        for (name, f1, s, b, a) in table {
            let (gb, ga) = (b_jump_limit(f1, s, 1.0).unwrap(), a_jump_limit(f1, s).unwrap());
            assert!((gb - b).abs() < 0.02, "{name}: B limit {gb}, digest {b}");
            assert!((ga - a).abs() < 0.02, "{name}: A limit {ga}, digest {a}");
            // The roots satisfy the printed equations.
            assert!((ga * ((ga - s).powi(2) - 1.0) / (2.0 * (ga - 1.0)) - f1 * f1).abs() < 1e-8);
            assert!((2.0 * f1 * f1 * (1.0 - 1.0 / gb) - (gb * gb - 1.0 - s * (2.0 + s))).abs() < 1e-8);
        }
    }

    /// The face load needed is 1 on the B-jump limit and the A limit's own
    /// on the A-jump limit; T6 (observed B-jump) needs 1.62.
    #[test]
    fn face_load_needed_is_k_on_both_limits() {
        for (f1, s) in [(3.0, 0.9), (3.29, 0.91), (3.77, 1.02)] {
            let yb = b_jump_limit(f1, s, 1.0).unwrap();
            assert!((face_load_needed(f1, s, yb) - 1.0).abs() < 1e-9);
            let ya = a_jump_limit(f1, s).unwrap();
            assert!((face_load_needed(f1, s, ya) - a_jump_face_load(s, ya)).abs() < 1e-9);
        }
        let k = face_load_needed(2.94, 0.85, 4.26);
        assert!((k - 1.62).abs() < 0.01, "{k}");
    }

    #[test]
    fn bisection_needs_a_sign_change() {
        assert_eq!(bisect(|x| x * x + 1.0, -1.0, 1.0), None);
        assert!((bisect(|x| x * x - 2.0, 0.0, 2.0).unwrap() - 2f64.sqrt()).abs() < 1e-10);
    }

    #[test]
    fn chart_has_title_axes_curves_and_one_marker_per_test() {
        let simulated = vec![("T1".to_string(), JumpType::BWave), ("T4".to_string(), JumpType::BJump)];
        let tests = chart_tests(&simulated);
        let svg = Svg::parse(regime_svg(&tests).unwrap());
        svg.assert_title(TITLE);
        svg.assert_text(X_DESC);
        svg.assert_text(Y_DESC);
        for name in ["T1", "T2", "T3", "T4", "T5", "T6", "T7"] {
            assert_eq!(svg.texts().iter().filter(|t| *t == name).count(), 1, "label {name}");
        }
        // Three limit curves: two solid polylines with ~200 points, one dashed.
        assert!(svg.polylines_with_at_least(150) >= 2);
        // Observed markers: 7 on the chart plus one legend glyph for each of
        // the four observed types; simulated: 2 plus two legend glyphs.
        assert_eq!(svg.count_coloured(OBSERVED_COLOUR), 7 + 4);
        assert_eq!(svg.count_coloured(SIMULATED_COLOUR), 2 + 2);
        svg.assert_text("observed: B-wave");
        svg.assert_text("simulated: B-jump");
        svg.assert_text("minimum B-jump limit (k = 1/2)");
    }
}
