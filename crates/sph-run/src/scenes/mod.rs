//! Case -> scene: the geometry and initial state of each scene kind, and the
//! numerical settings common to all of them.

pub mod bed_probes;
mod channel;
mod dam_break;
mod lattice;
mod poiseuille;
mod tank;
mod taylor_green;

use serde::Serialize;
use sph_core::{
    DensityRelaxation, KEpsilon, LinearEos, MixingLength, PairPrecision, PressureSmoothing, Scene, Slip, TailgateRamp,
    TimeStepControl, Turbulence, Vec2, Wall,
};

use crate::case::{BedCondition, Case, PairPrecisionKey, SceneSection, TailgateMeasure, TurbulenceModel};

pub use channel::{ChannelGeometry, ChannelSpec, GateSpec};

pub use lattice::{fill_rectangle, hydrostatic_density};

/// Geometry written to `run.json` for the analysis stages.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Geometry {
    /// Walls as polylines, fluid on the left [m].
    pub walls: Vec<WallJson>,
    /// Periodic extents in x [m], if any.
    pub periodic_x: Option<[f64; 2]>,
    /// Periodic extents in y [m], if any.
    pub periodic_y: Option<[f64; 2]>,
    /// Domain box [[x_min, y_min], [x_max, y_max]] [m].
    pub bounds: [[f64; 2]; 2],
    /// Initial water depth or characteristic length of the scene [m].
    pub reference_length: f64,
    /// Channel sections, bed and flow of a channel scene.
    pub channel: Option<ChannelGeometry>,
}

/// One wall in `run.json`.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct WallJson {
    /// Vertices [m].
    pub points: Vec<[f64; 2]>,
    /// `no_slip` or `free_slip`.
    pub slip: &'static str,
}

/// A scene ready for the solver, with its geometry for the record.
#[derive(Debug, Clone)]
pub struct BuiltScene {
    /// The solver's scene.
    pub scene: Scene,
    /// What `run.json` records.
    pub geometry: Geometry,
    /// x of the bed probe stations of a channel scene (two probes each in
    /// `scene.probes`, see [`bed_probes`]) [m]; empty: none.
    pub bed_stations: Vec<f64>,
}

/// Build the scene a case describes.
pub fn build_scene(case: &Case) -> BuiltScene {
    let dx = case.particles.spacing;
    let eos = LinearEos {
        rho0: case.fluid.rho0,
        c0: case.fluid.c0,
        p0: case.fluid.background_pressure,
    };
    let mut scene = Scene::with_defaults(dx, eos);
    scene.h = case.particles.h_over_spacing * dx;
    scene.gravity = Vec2::new(case.fluid.gravity[0], case.fluid.gravity[1]);
    scene.viscosity = case.fluid.viscosity;
    let n = &case.numerics;
    scene.xsph = n.xsph;
    scene.renormalise = n.renormalise;
    scene.shifting = n.shifting;
    scene.density_diffusion = n.density_diffusion;
    scene.artificial_viscosity = n.artificial_viscosity;
    scene.skin = n.skin;
    scene.pair_precision = match n.pair_precision {
        PairPrecisionKey::Double => PairPrecision::Double,
        PairPrecisionKey::Single => PairPrecision::Single,
    };
    scene.spray_threshold = (n.spray_threshold > 0.0).then_some(n.spray_threshold);
    scene.time_step = TimeStepControl {
        cfl: n.cfl,
        ..TimeStepControl::default()
    };
    scene.pressure_smoothing = n.pressure_smoothing.enabled.then_some(PressureSmoothing {
        strength: n.pressure_smoothing.strength,
        interval: n.pressure_smoothing.interval.max(1),
    });
    scene.density_relaxation = n.density_relaxation.enabled.then_some(DensityRelaxation {
        time: n.density_relaxation.time,
        interval: n.density_relaxation.interval.max(1),
    });
    let mut channel_geometry = None;
    let mut bed_stations = Vec::new();
    let reference_length = match &case.scene {
        SceneSection::Tank { width, depth, height } => tank::build(&mut scene, *width, *depth, *height),
        SceneSection::Poiseuille { gap, length, force } => poiseuille::build(&mut scene, *gap, *length, *force),
        SceneSection::TaylorGreen {
            side,
            velocity,
            reynolds,
        } => taylor_green::build(&mut scene, *side, *velocity, *reynolds),
        SceneSection::DamBreak {
            column_width,
            column_height,
            tank_length,
            tank_height,
        } => dam_break::build(&mut scene, *column_width, *column_height, *tank_length, *tank_height),
        SceneSection::Channel {
            length,
            height,
            step_x,
            step_height,
            inflow_depth,
            inflow_velocity,
            tailwater_depth,
            tailwater_velocity,
            initial_jump_x,
            bed,
            initially_dry,
            tailwater_weir,
            inflow_gate,
            inflow_at_drop,
            // Only the case check reads it: the layer is the same either way.
            subcritical_inflow: _,
            tailgate,
            tailgate_station,
            tailgate_response,
            tailgate_measure,
            tailgate_ramp,
            tailgate_ramp_from,
            tailgate_ramp_hold,
            tailgate_window,
            tailgate_setpoint,
            tailgate_gain,
        } => {
            let step_x = step_x.filter(|_| *step_height > 0.0);
            let spec = ChannelSpec {
                length: *length,
                height: *height,
                step_x,
                step_height: *step_height,
                y1: *inflow_depth,
                v1: *inflow_velocity,
                yt: *tailwater_depth,
                vt: tailwater_velocity.unwrap_or(inflow_velocity * inflow_depth / tailwater_depth),
                initial_jump_x: initial_jump_x.or(step_x).unwrap_or(0.5 * length),
                initially_dry: *initially_dry,
                weir: *tailwater_weir,
                gate: *inflow_gate,
                inflow_layer: step_x.filter(|_| *inflow_at_drop).map(|xs| {
                    crate::channel_metrics::upstream_flow(*inflow_depth, *inflow_velocity, case.fluid.viscosity, xs)
                }),
                tailgate: tailgate.then_some(GateSpec {
                    station: *tailgate_station,
                    response: *tailgate_response,
                    momentum: *tailgate_measure == TailgateMeasure::Momentum,
                    ramp: (*tailgate_ramp > 0.0).then_some(TailgateRamp {
                        from: *tailgate_ramp_from,
                        time: *tailgate_ramp,
                        hold: *tailgate_ramp_hold,
                    }),
                    window: *tailgate_window,
                    setpoint: *tailgate_setpoint,
                    gain: *tailgate_gain,
                }),
                slip: match bed {
                    BedCondition::NoSlip => Slip::NoSlip,
                    BedCondition::FreeSlip => Slip::FreeSlip,
                    BedCondition::WallFunction => Slip::WallFunction,
                },
            };
            let geometry = channel::build(&mut scene, &spec);
            let station_spacing = case.output.bed_probes.unwrap_or(dx);
            if station_spacing > 0.0 {
                bed_stations = bed_probes::stations(&geometry, station_spacing);
                scene.probes = bed_probes::probes(&geometry, &bed_stations);
                scene.probe_interval = Some(case.output.interval / case.output.bed_subintervals() as f64);
            }
            channel_geometry = Some(geometry);
            *inflow_depth
        }
    };
    scene.turbulence = turbulence(case, channel_geometry.as_ref(), reference_length);
    let mut geometry = geometry_of(&scene, reference_length);
    geometry.channel = channel_geometry;
    BuiltScene {
        scene,
        geometry,
        bed_stations,
    }
}

fn geometry_of(scene: &Scene, reference_length: f64) -> Geometry {
    Geometry {
        walls: scene
            .walls
            .iter()
            .map(|w| WallJson {
                points: w.points.iter().map(|p| [p.x, p.y]).collect(),
                slip: match w.slip {
                    Slip::NoSlip => "no_slip",
                    Slip::FreeSlip => "free_slip",
                    Slip::WallFunction => "wall_function",
                },
            })
            .collect(),
        periodic_x: scene.periodic.x.map(|(a, b)| [a, b]),
        periodic_y: scene.periodic.y.map(|(a, b)| [a, b]),
        bounds: [
            [scene.bounds.0.x, scene.bounds.0.y],
            [scene.bounds.1.x, scene.bounds.1.y],
        ],
        reference_length,
        channel: None,
    }
}

/// The turbulence closure of the case (k-epsilon: with the inflow k and eps,
/// which the solver gives every created inflow particle).
fn turbulence(case: &Case, channel: Option<&ChannelGeometry>, reference_length: f64) -> Option<Turbulence> {
    let t = &case.turbulence;
    match t.model {
        TurbulenceModel::None => None,
        TurbulenceModel::MixingLength => {
            let l_max = t
                .l_max
                .unwrap_or_else(|| 0.5 * channel.map_or(reference_length, |c| c.yt));
            let prandtl = MixingLength::prandtl(l_max);
            Some(Turbulence::MixingLength(MixingLength {
                c_mu: t.c_mu.unwrap_or(prandtl.c_mu),
                kappa: t.kappa,
                surface_threshold: t.surface_threshold,
                shear_layer: t.shear_layer,
                ..prandtl
            }))
        }
        TurbulenceModel::KEpsilon => {
            let standard = KEpsilon::default();
            let model = KEpsilon {
                c_mu: t.c_mu.unwrap_or(standard.c_mu),
                ..standard
            };
            let (speed, depth) = channel.map_or((1.0, reference_length), |c| (c.v1, c.y1));
            let (k_in, eps_in) = model.stream_values(speed, t.intensity, t.length_scale * depth);
            Some(Turbulence::KEpsilon { model, k_in, eps_in })
        }
    }
}

/// An open-topped rectangular tank wall: left wall down, bed, right wall up.
pub fn open_tank(x0: f64, x1: f64, height: f64, slip: Slip) -> Wall {
    Wall {
        points: vec![
            Vec2::new(x0, height),
            Vec2::new(x0, 0.0),
            Vec2::new(x1, 0.0),
            Vec2::new(x1, height),
        ],
        slip,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::load_repo_case;

    fn closure(file: &str, set: &[&str]) -> Option<Turbulence> {
        build_scene(&load_repo_case(file, set).unwrap()).scene.turbulence
    }

    #[test]
    fn each_closure_takes_its_own_coefficient_unless_the_case_sets_one() {
        let c_mu = |t: Option<Turbulence>| match t {
            Some(Turbulence::MixingLength(m)) => ("mixing length", m.c_mu),
            Some(Turbulence::KEpsilon { model, .. }) => ("k-epsilon", model.c_mu),
            None => ("none", f64::NAN),
        };
        // Prandtl's mixing length; Launder and Spalding's k-epsilon.
        assert_eq!(c_mu(closure("T1.toml", &[])), ("mixing length", 1.0));
        assert_eq!(c_mu(closure("T1b.toml", &[])), ("k-epsilon", 0.09));
        // The paper's printed form on request.
        assert_eq!(
            c_mu(closure("T1.toml", &["turbulence.c_mu=0.09"])),
            ("mixing length", 0.09)
        );
        let e = load_repo_case("T1.toml", &["turbulence.c_mu=-1"])
            .unwrap_err()
            .to_string();
        assert!(e.contains("T1.toml") && e.contains("turbulence.c_mu"), "{e}");
    }
}
