//! Case -> scene: the geometry and initial state of each scene kind, and the
//! numerical settings common to all of them.

mod dam_break;
mod lattice;
mod poiseuille;
mod tank;
mod taylor_green;

use serde::Serialize;
use sph_core::{LinearEos, PressureSmoothing, Scene, Slip, TimeStepControl, Vec2, Wall};

use crate::case::{Case, SceneSection};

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
    scene.artificial_viscosity = n.artificial_viscosity;
    scene.skin = n.skin;
    scene.time_step = TimeStepControl {
        cfl: n.cfl,
        ..TimeStepControl::default()
    };
    scene.pressure_smoothing = n.pressure_smoothing.enabled.then_some(PressureSmoothing {
        strength: n.pressure_smoothing.strength,
        interval: n.pressure_smoothing.interval.max(1),
    });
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
    };
    let geometry = geometry_of(&scene, reference_length);
    BuiltScene { scene, geometry }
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
