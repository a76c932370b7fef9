//! Subcritical outflow buffer (paper Sec. 3).
//!
//! A fluid particle that crosses the outflow section takes the velocity Vt
//! and the hydrostatic pressure of the tailwater head yt at its elevation;
//! both stay frozen (as do k and epsilon) while it crosses the buffer, 2h
//! wide, so the fluid upstream of the section sees a full kernel support of
//! buffer particles. A particle that leaves the buffer is removed.
//!
//! In the mean the buffer passes Vt times the depth that arrives at it, so
//! with Vt = q / yt mass conservation alone would hold the tailwater at yt;
//! the frozen hydrostatic pressure transmits the matching momentum flux.
//! In practice the channel's friction (laminar, eddy and artificial
//! viscosity) makes the surface fall towards the buffer, and the tailwater
//! upstream settles a few per cent above yt (5 % on T1 after 40 s).
//!
//! The optional [`Tailgate`] does what the laboratory does: it measures the
//! tailwater depth at a station upstream of the buffer and slowly raises or
//! lowers the buffer's head (and with it the frozen pressure, the weir
//! level and the frozen velocity q / head) until the depth at the station
//! is yt. It is an integral controller on a low-pass filtered depth.
//!
//! What it measures at the station is either the depth of the surface or,
//! with `momentum`, the momentum depth: the subcritical depth y_M whose
//! uniform flow carries the momentum flux the station measures,
//! q^2 / y_M + g y_M^2 / 2 = sum_i (u_i^2 + (p_i - p0) / rho0) V_i / w.
//! Laboratory tailwater depths are read where the velocity is uniform; 1.5 m
//! behind the jump the flow over a frictionless bed is still the roller's
//! wall jet (sum u^2 V / w 8 % above q^2 / y on the classical jump rung), so
//! holding its surface at yt holds a momentum flux that, once uniform, would
//! stand above yt. On a frictionless bed the momentum flux is what carries
//! over unchanged to where the laboratory reads yt.
//!
//! With a [`TailgateRamp`] the gate starts low and is raised to yt, as a
//! laboratory sets a jump: the target (and the head until the controller
//! engages) rises linearly from `from` yt at t = 0 to yt at `time`. A
//! channel that fills from dry against the full head yt sends a bore
//! upstream whose momentum carries it past the jump's place: on T1 the toe
//! ran from the outflow to 0.11 m from the inflow by 40 s before it came
//! back, and on a frictionless upper bed an A-jump has no restoring force,
//! so that start decided much of the run (session-8 note).

use crate::eos::LinearEos;
use crate::math::{Real, Vec2};

/// The outflow buffer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outflow {
    /// Outflow section [m]: fluid downstream of it joins the buffer.
    pub section_x: Real,
    /// Buffer width [m] (at least 2h).
    pub width: Real,
    /// Bed elevation under the buffer [m].
    pub bed: Real,
    /// Tailwater depth yt [m].
    pub depth: Real,
    /// Tailwater velocity Vt [m/s].
    pub velocity: Real,
    /// Hold the level like a tailgate: buffer particles above the tailwater
    /// surface (bed + yt) spill and are removed at once.
    pub weir: bool,
    /// Level control of the head (None: the head stays yt).
    pub tailgate: Option<Tailgate>,
}

/// An integral controller that sets the buffer's head so that the tailwater
/// depth at a station upstream of the buffer is the target yt.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tailgate {
    /// Station where the depth is measured [m].
    pub station_x: Real,
    /// Half-width of the measuring window around the station [m].
    pub half_width: Real,
    /// Target depth at the station [m] (Table 1's yt; for a gate that
    /// holds a jump's toe, the mean depth its window reads with the toe
    /// at the window's centre).
    pub target: Real,
    /// Nominal head of the buffer [m] (yt): the head before the
    /// controller engages (on a ramp, scaled as the target), and the
    /// centre of its range.
    pub head: Real,
    /// Discharge per unit width the buffer passes at the target, Vt yt [m^2/s].
    pub discharge: Real,
    /// Integral time: a depth error e moves the head by e per this time [s].
    pub response_time: Real,
    /// Proportional control instead (None: integral): the head is
    /// `head` + gain x (target - measured). A gate that holds a toe needs
    /// it: the toe integrates the head's error by itself (it moves while
    /// the momentum is out of balance), and an integral gate on that
    /// oscillated (session 11: the toe between 0.05 and 1.4 m).
    pub gain: Option<Real>,
    /// Time constant of the low-pass filter on the measured depth [s].
    pub filter_time: Real,
    /// Control the momentum depth instead of the surface depth.
    pub momentum: bool,
    /// Raise the target from below yt at the start (None: yt from t = 0).
    pub ramp: Option<TailgateRamp>,
}

/// The start of a raised (or lowered) tailgate: the target is `from` x yt
/// from t = 0 to t = `hold` and moves linearly to yt at t = `time`.
/// `from` above 1 lowers the gate: the jump then forms at a tailwater above
/// the test's and comes to it from the A-jump side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TailgateRamp {
    /// Starting fraction of the target depth (within the gate's range,
    /// 1 / [`Tailgate::RANGE`] < from <= [`Tailgate::RANGE`]).
    pub from: Real,
    /// Time at which the target reaches yt [s].
    pub time: Real,
    /// Time the gate stays at `from` before it rises (0 <= hold < time) [s]:
    /// the channel fills and the jump settles at the low tailwater first, so
    /// that the rise moves a settled jump, slowly.
    pub hold: Real,
}

/// The controller's state (part of a checkpoint).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TailgateState {
    /// Filtered depth at the station [m]; None until the station is wet.
    pub filtered: Option<Real>,
    /// Time of the last update [s].
    pub last_time: Real,
    /// Time the controller engaged [s]: for one filter time from then the
    /// filtered depth is the running mean of the readings (see
    /// [`Tailgate::update`]).
    pub engaged_at: Real,
}

impl Tailgate {
    /// Fraction of the target depth the station must first reach before the
    /// controller engages: a channel filling from dry has no level to hold,
    /// and integrating the error while it fills winds the head up (at 0.9
    /// the head rose to 1.06 yt on T1 by 12 s and the level overshot).
    pub const ENGAGE: Real = 1.0;
    /// The head stays within this factor of the nominal head either way.
    pub const RANGE: Real = 1.5;

    /// Update the buffer `out` at `time` from the depth `measured` at the
    /// station [m] (the surface or the momentum depth); `surface` is the
    /// surface depth there, which decides when the controller engages (the
    /// momentum depth of the first surge passing a station still filling
    /// read above yt, and the head then wound up to 1.26 yt on T1 by 14 s).
    /// Until it engages, the head is [`Self::head_at`] (yt without a ramp);
    /// it engages only once the ramp is over: engaged on the ramp, it met a
    /// station still filling below the low early target, integrated that
    /// error and wound the head up to 1.17 yt by 28 s (T1), and the
    /// tailwater that followed pushed the jump to the inflow.
    pub fn update(&self, state: &mut TailgateState, out: &mut Outflow, measured: Real, surface: Real, time: Real) {
        let dt = (time - state.last_time).max(0.0);
        state.last_time = time;
        let target = self.target_at(time);
        let filtered = match state.filtered {
            None => {
                if surface >= Self::ENGAGE * target && self.ramp.is_none_or(|r| time >= r.time) {
                    state.filtered = Some(measured);
                    state.engaged_at = time;
                } else if self.ramp.is_some() {
                    out.depth = self.head_at(time);
                    out.velocity = self.discharge / out.depth;
                }
                return;
            }
            // The filter's memory grows from the engagement to `filter_time`:
            // at first the running mean of the readings since engagement
            // (each weighed by its time step), then the exponential
            // low-pass. Started from the one reading at which it engaged,
            // the filter kept that reading's error for a filter time, and
            // that reading is biased: the surface first reaches the target
            // when the acoustic mode of a channel started full lifts the
            // column, i.e. at its pressure minimum. On T6 at 0.0025 m the
            // head wound up to 0.175 m by 3 s for yt = 0.161 m, at the rate
            // of a filter started from about 0.08 m (session 35).
            Some(f) => {
                let memory = (time - state.engaged_at).min(self.filter_time);
                let weight = if memory > 0.0 { (dt / memory).min(1.0) } else { 0.0 };
                f + (measured - f) * weight
            }
        };
        state.filtered = Some(filtered);
        let head = match self.gain {
            Some(k) => self.head + k * (target - filtered),
            None => out.depth + (target - filtered) * dt / self.response_time,
        };
        out.depth = head.clamp(self.head / Self::RANGE, self.head * Self::RANGE);
        out.velocity = self.discharge / out.depth;
    }

    /// The depth the gate holds at `time` [s]: the target, or on the ramp
    /// below it.
    pub fn target_at(&self, time: Real) -> Real {
        self.target * self.ramp_fraction(time)
    }

    /// The head before the controller engages at `time` [s]: the nominal
    /// head, or on the ramp below it (the buffer's head at t = 0).
    pub fn head_at(&self, time: Real) -> Real {
        self.head * self.ramp_fraction(time)
    }

    /// The ramp's fraction of the full head and target at `time` [s].
    fn ramp_fraction(&self, time: Real) -> Real {
        match self.ramp {
            Some(r) if time < r.time => r.from + (1.0 - r.from) * ((time - r.hold) / (r.time - r.hold)).max(0.0),
            _ => 1.0,
        }
    }

    /// Depth of the water at the station [m] above `bed`: in each column of
    /// width about three spacings in the window, the top of the particle
    /// column that stands on the bed (climbing from the bed, a gap of more
    /// than two spacings ends it, so spray does not count) plus half a
    /// spacing; averaged over the columns (a dry column counts as zero).
    /// Columns one spacing wide are too narrow: in a disordered particle
    /// set they have vertical gaps, and the depth read 0.10 m for 0.17 m.
    pub fn measure(&self, pos: &[Vec2], bed: Real, spacing: Real, scratch: &mut Vec<(u32, Real)>) -> Real {
        let x0 = self.station_x - self.half_width;
        let columns = ((2.0 * self.half_width / (3.0 * spacing)).round() as u32).max(1);
        let width = 2.0 * self.half_width / columns as Real;
        scratch.clear();
        scratch.extend(pos.iter().filter_map(|x| {
            let c = ((x.x - x0) / width).floor();
            (c >= 0.0 && c < columns as Real).then_some((c as u32, x.y))
        }));
        scratch.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
        let mut total = 0.0;
        let mut k = 0;
        for c in 0..columns {
            let mut top: Option<Real> = None;
            while k < scratch.len() && scratch[k].0 == c {
                let y = scratch[k].1;
                let reach = top.unwrap_or(bed);
                if y - reach <= 2.0 * spacing {
                    top = Some(y.max(reach));
                }
                k += 1;
            }
            total += top.map_or(0.0, |t| t + 0.5 * spacing - bed);
        }
        total / columns as Real
    }
}

/// The subcritical depth [m] of a uniform flow of discharge `q` [m^2/s]
/// whose momentum flux per unit width, q^2 / y + g y^2 / 2, is `flux`
/// [m^3/s^2]; the critical depth where `flux` is below the critical minimum.
pub fn momentum_depth(flux: Real, q: Real, g: Real) -> Real {
    let critical = (q * q / g).cbrt();
    let f = |y: Real| q * q / y + 0.5 * g * y * y - flux;
    if f(critical) >= 0.0 {
        return critical;
    }
    // f rises monotonically above the critical depth: bisect, then it is exact to round-off.
    let (mut lo, mut hi) = (critical, critical.max((2.0 * flux / g).sqrt()) * 2.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// What a [`Tailgate`] reads of the real particles.
pub struct StationField<'a> {
    /// Positions [m].
    pub pos: &'a [Vec2],
    /// Velocities [m/s].
    pub vel: &'a [Vec2],
    /// Pressures [Pa].
    pub p: &'a [Real],
    /// Masses [kg/m].
    pub mass: &'a [Real],
    /// Densities [kg/m^3].
    pub rho: &'a [Real],
}

impl Tailgate {
    /// Momentum depth at the station [m] (see the module doc): the momentum
    /// flux of the particles in the window, per unit width, turned into the
    /// depth of the uniform flow of the gate's discharge that carries it.
    pub fn measure_momentum(&self, f: &StationField, eos: &LinearEos, g: Real) -> Real {
        let (x0, x1) = (self.station_x - self.half_width, self.station_x + self.half_width);
        let flux: Real = (0..f.pos.len())
            .filter(|&i| (x0..x1).contains(&f.pos[i].x))
            .map(|i| (f.vel[i].x * f.vel[i].x + (f.p[i] - eos.p0) / eos.rho0) * f.mass[i] / f.rho[i])
            .sum::<Real>()
            / (x1 - x0);
        momentum_depth(flux, self.discharge, g)
    }
}

impl Outflow {
    /// Hydrostatic pressure of the head yt at elevation `y` [Pa], never below p0.
    pub fn pressure(&self, y: Real, eos: &LinearEos, gravity: Vec2) -> Real {
        eos.p0 + eos.rho0 * gravity.y.abs() * (self.bed + self.depth - y).max(0.0)
    }

    /// The frozen velocity [m/s].
    pub fn velocity_vector(&self) -> Vec2 {
        Vec2::new(self.velocity, 0.0)
    }

    /// Whether a buffer particle at `x` has left the buffer (downstream,
    /// or over the weir).
    pub fn has_left(&self, x: Vec2) -> bool {
        x.x > self.section_x + self.width || (self.weir && x.y > self.bed + self.depth)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tailwater_pressure_and_exit() {
        let out = Outflow {
            section_x: 1.97,
            width: 0.03,
            bed: 0.0,
            depth: 0.1663,
            velocity: 0.406,
            weir: false,
            tailgate: None,
        };
        let eos = LinearEos {
            rho0: 1000.0,
            c0: 30.0,
            p0: 0.0,
        };
        let g = Vec2::new(0.0, -9.81);
        assert!((out.pressure(0.0, &eos, g) - 9810.0 * 0.1663).abs() < 1e-9);
        assert_eq!(out.pressure(0.3, &eos, g), 0.0);
        assert!(!out.has_left(Vec2::new(1.99, 0.1)));
        assert!(out.has_left(Vec2::new(2.0001, 0.1)));
        // Only with the weir does a particle above the tailwater surface spill.
        assert!(!out.has_left(Vec2::new(1.98, 0.17)));
        let weir = Outflow { weir: true, ..out };
        assert!(weir.has_left(Vec2::new(1.98, 0.17)));
        assert!(!weir.has_left(Vec2::new(1.98, 0.16)));
    }

    /// The outflow buffer of the gate tests under `gate`, at head `depth`.
    fn gated_buffer(gate: Tailgate, depth: Real, velocity: Real) -> Outflow {
        Outflow {
            section_x: 1.97,
            width: 0.03,
            bed: 0.0,
            depth,
            velocity,
            weir: true,
            tailgate: Some(gate),
        }
    }

    fn gate() -> Tailgate {
        Tailgate {
            station_x: 1.67,
            half_width: 0.05,
            target: 0.16,
            head: 0.16,
            discharge: 0.064,
            response_time: 5.0,
            gain: None,
            filter_time: 1.0,
            momentum: false,
            ramp: None,
        }
    }

    #[test]
    fn a_ramped_gate_raises_the_head_to_yt_and_engages_after_the_ramp() {
        let g = Tailgate {
            ramp: Some(TailgateRamp {
                from: 0.8,
                time: 20.0,
                hold: 0.0,
            }),
            ..gate()
        };
        assert!((g.target_at(0.0) - 0.128).abs() < 1e-12);
        assert!((g.target_at(10.0) - 0.144).abs() < 1e-12);
        assert_eq!(g.target_at(20.0), 0.16);
        assert_eq!(g.target_at(500.0), 0.16);
        let mut out = gated_buffer(g, 0.128, 0.5);
        let mut state = TailgateState::default();
        // Filling (the station below the ramp's target): the head follows the ramp.
        g.update(&mut state, &mut out, 0.05, 0.05, 5.0);
        assert_eq!(state.filtered, None);
        assert!((out.depth - 0.136).abs() < 1e-12 && (out.velocity - 0.064 / 0.136).abs() < 1e-12);
        // The station at the ramp's target (0.144) at 10 s: still on the
        // ramp, so the controller waits.
        g.update(&mut state, &mut out, 0.145, 0.145, 10.0);
        assert_eq!(state.filtered, None);
        assert!((out.depth - 0.144).abs() < 1e-12);
        // After the ramp the head is yt; the station reaches yt at 21 s:
        // engaged; 1 s later it reads 5 mm deep: the head falls by 0.005 / 5.
        g.update(&mut state, &mut out, 0.15, 0.15, 20.5);
        assert_eq!((state.filtered, out.depth), (None, 0.16));
        g.update(&mut state, &mut out, 0.16, 0.16, 21.0);
        assert_eq!(state.filtered, Some(0.16));
        g.update(&mut state, &mut out, 0.165, 0.165, 22.0);
        assert!((out.depth - (0.16 - 0.005 / 5.0)).abs() < 1e-12, "{}", out.depth);
    }

    /// A ramp from above lowers the head to yt, and the controller engages
    /// at its end with the station above the target.
    #[test]
    fn a_ramp_from_above_lowers_the_head_to_yt() {
        let g = Tailgate {
            ramp: Some(TailgateRamp {
                from: 1.25,
                time: 40.0,
                hold: 20.0,
            }),
            ..gate()
        };
        assert!((g.target_at(10.0) - 0.2).abs() < 1e-12);
        assert!((g.target_at(30.0) - 0.18).abs() < 1e-12);
        let mut out = gated_buffer(g, 0.2, 0.5);
        let mut state = TailgateState::default();
        g.update(&mut state, &mut out, 0.19, 0.19, 30.0);
        assert_eq!(state.filtered, None);
        assert!((out.depth - 0.18).abs() < 1e-12 && (out.velocity - 0.064 / 0.18).abs() < 1e-12);
        // Past the ramp the station, still high, engages the controller,
        // which then lowers the head further.
        g.update(&mut state, &mut out, 0.17, 0.17, 40.0);
        assert_eq!(state.filtered, Some(0.17));
        g.update(&mut state, &mut out, 0.17, 0.17, 41.0);
        assert!(out.depth < 0.18, "{}", out.depth);
    }

    /// A held ramp stays at its start until `hold`, then rises linearly to
    /// yt at `time`; and the controller still waits for the ramp's end.
    #[test]
    fn a_held_ramp_waits_at_its_start_then_rises_to_yt() {
        let g = Tailgate {
            ramp: Some(TailgateRamp {
                from: 0.85,
                time: 100.0,
                hold: 40.0,
            }),
            ..gate()
        };
        for t in [0.0, 20.0, 40.0] {
            assert!((g.target_at(t) - 0.85 * 0.16).abs() < 1e-12, "{t}");
            assert!((g.head_at(t) - 0.85 * 0.16).abs() < 1e-12, "{t}");
        }
        assert!((g.target_at(70.0) - 0.925 * 0.16).abs() < 1e-12);
        assert_eq!(g.target_at(100.0), 0.16);
        let mut out = gated_buffer(g, 0.136, 0.5);
        let mut state = TailgateState::default();
        // The station at the held target at 50 s: the ramp is not over.
        g.update(&mut state, &mut out, 0.14, 0.14, 50.0);
        assert_eq!(state.filtered, None);
        assert!((out.depth - (0.85 + 0.15 * 10.0 / 60.0) * 0.16).abs() < 1e-12);
    }

    /// A gate that holds a jump's toe: its window reads the mean of y1 and
    /// y2 with the toe at the centre, and the head is yt's. A toe gone
    /// upstream (the window deeper than the target) lowers the head, and
    /// the head's range is about yt, not about the window's target.
    #[test]
    fn a_toe_holding_gate_lowers_the_head_when_the_toe_goes_upstream() {
        let g = Tailgate {
            target: 0.09,
            head: 0.1465,
            discharge: 0.0675,
            ..gate()
        };
        let mut out = gated_buffer(g, 0.1465, 0.0675 / 0.1465);
        let mut state = TailgateState::default();
        g.update(&mut state, &mut out, 0.09, 0.09, 0.0);
        assert_eq!(state.filtered, Some(0.09));
        assert_eq!(out.depth, 0.1465);
        g.update(&mut state, &mut out, 0.10, 0.10, 1.0);
        assert!((out.depth - (0.1465 - 0.01 / 5.0)).abs() < 1e-12, "{}", out.depth);
        for k in 2..2000 {
            g.update(&mut state, &mut out, 0.20, 0.20, k as Real);
        }
        assert!((out.depth - 0.1465 / Tailgate::RANGE).abs() < 1e-12, "{}", out.depth);
        // Proportional: the head is yt's plus the gain times the error, at once.
        let p = Tailgate { gain: Some(0.5), ..g };
        let mut state = TailgateState::default();
        p.update(&mut state, &mut out, 0.09, 0.09, 0.0);
        p.update(&mut state, &mut out, 0.10, 0.10, 1.0);
        assert!((out.depth - (0.1465 - 0.5 * 0.01)).abs() < 1e-12, "{}", out.depth);
    }

    #[test]
    fn momentum_depth_of_uniform_flow_is_its_depth_and_a_wall_jet_reads_deeper() {
        let (q, g) = (0.0595, 9.81);
        // Subcritical depths (the critical depth is 0.0712 m).
        for y in [0.08, 0.1663, 0.3] {
            let flux = q * q / y + 0.5 * g * y * y;
            assert!((momentum_depth(flux, q, g) - y).abs() < 1e-12, "{y}");
        }
        // Below the critical minimum: the critical depth.
        let yc = (q * q / g).cbrt();
        assert!((momentum_depth(0.0, q, g) - yc).abs() < 1e-15);
        // A window of still-to-uniform water 0.16 deep, u = q / 0.16, hydrostatic p.
        let eos = LinearEos {
            rho0: 1000.0,
            c0: 30.0,
            p0: 0.0,
        };
        let dx = 0.01;
        let gate = Tailgate {
            discharge: 0.16 * 0.4,
            ..gate()
        };
        let (mut pos, mut p) = (Vec::new(), Vec::new());
        for c in 0..10 {
            for j in 0..16 {
                let y = (j as Real + 0.5) * dx;
                pos.push(Vec2::new(1.62 + (c as Real + 0.5) * dx, y));
                p.push(1000.0 * g * (0.16 - y));
            }
        }
        let (mass, rho) = (vec![1000.0 * dx * dx; pos.len()], vec![1000.0; pos.len()]);
        let uniform = vec![Vec2::new(0.4, 0.0); pos.len()];
        let field = StationField {
            pos: &pos,
            vel: &uniform,
            p: &p,
            mass: &mass,
            rho: &rho,
        };
        // The midpoint rule on the hydrostatic column is exact (linear p):
        // the momentum depth is the depth.
        let read = gate.measure_momentum(&field, &eos, g);
        assert!((read - 0.16).abs() < 1e-9, "{read}");
        // The same discharge as a wall jet (u from 0.6 at the bed to 0.2 at
        // the surface, beta = 1.083): more momentum flux, a uniform
        // equivalent 1.5 mm (0.9 %) deeper.
        let jet: Vec<Vec2> = pos.iter().map(|x| Vec2::new(0.6 - 0.4 * x.y / 0.16, 0.0)).collect();
        let field = StationField { vel: &jet, ..field };
        let beta = jet.iter().map(|v| v.x * v.x).sum::<Real>() * dx * dx / 0.1 / (0.064 * 0.064 / 0.16);
        let read = gate.measure_momentum(&field, &eos, g);
        let expected = momentum_depth(beta * 0.064 * 0.064 / 0.16 + 0.5 * g * 0.16 * 0.16, 0.064, g);
        assert!(
            beta > 1.08 && (read - expected).abs() < 1e-12 && read > 0.161,
            "beta {beta}, read {read}"
        );
    }

    #[test]
    fn station_depth_ignores_spray_and_counts_dry_columns() {
        let dx = 0.01;
        let mut pos = Vec::new();
        // Water 0.16 deep over the window 1.62..1.72 (particle centres at
        // (j + 0.5) dx, rows shifted by half a spacing every other row,
        // one particle in seven missing) and a drop 0.1 m above the surface.
        for j in 0..16 {
            for c in 0..10 {
                if (7 * j + c) % 7 != 3 {
                    let shift = if j % 2 == 0 { 0.25 } else { 0.75 };
                    pos.push(Vec2::new(1.62 + (c as Real + shift) * dx, (j as Real + 0.5) * dx));
                }
            }
        }
        pos.push(Vec2::new(1.625, 0.26));
        let depth = gate().measure(&pos, 0.0, dx, &mut Vec::new());
        assert!((depth - 0.16).abs() < 1e-12, "{depth}");
        // Only the first third wet: the dry columns count as zero.
        pos.retain(|x| x.x < 1.62 + 0.1 / 3.0);
        let depth = gate().measure(&pos, 0.0, dx, &mut Vec::new());
        assert!((depth - 0.16 / 3.0).abs() < 1e-12, "{depth}");
    }

    #[test]
    fn head_falls_when_the_station_is_too_deep_and_waits_for_water() {
        let g = gate();
        let mut out = gated_buffer(g, 0.16, 0.4);
        let mut state = TailgateState::default();
        // A dry station: nothing moves.
        g.update(&mut state, &mut out, 0.05, 0.05, 1.0);
        assert_eq!((state.filtered, out.depth), (None, 0.16));
        // A surge passing the station reads a deep momentum depth while the
        // surface is still low: the controller waits for the surface.
        g.update(&mut state, &mut out, 0.2, 0.05, 1.0);
        assert_eq!((state.filtered, out.depth), (None, 0.16));
        // 5 % too deep for 1 s: the head falls by 0.05 * 0.16 * 1 / 5.
        g.update(&mut state, &mut out, 0.168, 0.168, 2.0);
        g.update(&mut state, &mut out, 0.168, 0.168, 3.0);
        assert!((out.depth - (0.16 - 0.008 / 5.0)).abs() < 1e-12, "{}", out.depth);
        assert!((out.velocity - 0.064 / out.depth).abs() < 1e-12);
        // The head never leaves its range.
        g.update(&mut state, &mut out, 1.0, 1.0, 1000.0);
        assert!((out.depth - 0.16 / Tailgate::RANGE).abs() < 1e-12);
    }

    /// A channel started full engages its gate when the acoustic mode first
    /// lifts the surface to yt, at the mode's pressure minimum, where the
    /// momentum depth reads far below yt (T6 at 0.0025 m: about 0.08 m for
    /// 0.161 m, from the head's rise). The filter must not keep that one
    /// reading: with the readings at the target from then on, the head stays
    /// within 0.1 mm of yt (a filter started from the reading wound it up by
    /// 14 mm in 2 s).
    /// Readings that swing either side of the target, as the acoustic mode
    /// makes them, average to it.
    #[test]
    fn the_reading_at_engagement_does_not_wind_the_head_up() {
        let g = gate();
        let dt = 1e-4;
        let mut out = gated_buffer(g, 0.16, 0.4);
        let mut state = TailgateState::default();
        g.update(&mut state, &mut out, 0.08, 0.1601, 0.0);
        assert_eq!(state.filtered, Some(0.08));
        for k in 1..=20_000 {
            g.update(&mut state, &mut out, 0.16, 0.16, k as Real * dt);
        }
        assert!((out.depth - 0.16).abs() < 1e-4, "head {}", out.depth);
        // The same start with a swinging reading (period 0.02 s, +-0.015 m).
        let mut out = gated_buffer(g, 0.16, 0.4);
        let mut state = TailgateState::default();
        g.update(&mut state, &mut out, 0.08, 0.1601, 0.0);
        for k in 1..=20_000 {
            let t = k as Real * dt;
            let reading = 0.16 + 0.015 * (2.0 * std::f64::consts::PI * t / 0.02).sin();
            g.update(&mut state, &mut out, reading, reading, t);
        }
        assert!((out.depth - 0.16).abs() < 1e-4, "head {}", out.depth);
        let f = state.filtered.unwrap();
        assert!((f - 0.16).abs() < 2e-3, "filtered {f}");
    }
}
