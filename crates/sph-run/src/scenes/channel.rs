//! Open channel with an inflow layer, an outflow buffer and an optional
//! abrupt drop (the paper's set-up, Sec. 3 and 4).
//!
//! x = 0 is the inflow section: the inflow layer lies upstream of it, the
//! fluid between it and the outflow section at `length - 2h`, the outflow
//! buffer beyond. The bed is one polyline of ghost walls: the upper bed at
//! height s up to the drop, the vertical face, the lower bed at 0, extended
//! under both buffers so buffer particles have ghosts too.
//!
//! With `gate`, a sluice gate stands over the inflow section: a vertical
//! wall from the top of the domain down to the inflow surface s + y1. The
//! stream passes under its lip and never touches it; a roller that travels
//! up the stream (an A-jump above its limit) meets the gate, as it would in
//! a flume, instead of spilling over the inflow layer and out of the domain.
//! No fluid particle above the lip within reach of the gate: no images, no
//! cost.
//!
//! The initial state is the inflow layer continued downstream to
//! `initial_jump_x`, then tailwater with its surface yt above the lower bed
//! moving at Vt (or, `initially_dry`, the inflow layer alone). With
//! `initial_jump_x` upstream of the drop the tailwater also covers the upper
//! bed there, and the stream enters a pool instead of hitting a wall of
//! water at the drop (which collapses violently onto it). Both
//! regions are lattices with `round(depth / Sigma)` rows spaced to fill the
//! depth exactly and columns spaced so every particle has the area Sigma^2.

use sph_core::{Inflow, LinearEos, Outflow, ParticleInit, Scene, Slip, Tailgate, TailgateRamp, Vec2, Wall};

/// The channel as the analysis needs it (written to `run.json` and the frames).
#[derive(Debug, Clone, Copy, serde::Serialize, PartialEq)]
pub struct ChannelGeometry {
    /// Inflow section [m].
    pub x_inflow: f64,
    /// Outflow section [m].
    pub x_outflow: f64,
    /// Lower bed elevation [m].
    pub bed_lower: f64,
    /// Drop position [m] (None: flat bed).
    pub step_x: Option<f64>,
    /// Drop height s [m].
    pub step_height: f64,
    /// Inflow depth y1 [m].
    pub y1: f64,
    /// Inflow velocity V1 [m/s].
    pub v1: f64,
    /// Depth of the inflow layer [m]: y1, or with `inflow_at_drop` the
    /// depth that reaches the drop y1 deep.
    pub inflow_layer_depth: f64,
    /// Velocity of the inflow layer [m/s] (V1, or as the depth).
    pub inflow_layer_velocity: f64,
    /// Tailwater depth yt [m].
    pub yt: f64,
    /// Tailwater velocity Vt [m/s].
    pub vt: f64,
    /// Particle spacing [m].
    pub spacing: f64,
    /// Smoothing length [m].
    pub h: f64,
}

impl ChannelGeometry {
    /// Bed elevation at `x` [m].
    pub fn bed(&self, x: f64) -> f64 {
        match self.step_x {
            Some(xs) if x < xs => self.bed_lower + self.step_height,
            _ => self.bed_lower,
        }
    }
}

/// Parameters of [`build`].
#[derive(Debug, Clone, Copy)]
pub struct ChannelSpec {
    /// Inflow section to end of the outflow buffer [m].
    pub length: f64,
    /// Domain height [m].
    pub height: f64,
    /// Drop position [m].
    pub step_x: Option<f64>,
    /// Drop height [m].
    pub step_height: f64,
    /// y1 [m].
    pub y1: f64,
    /// V1 [m/s].
    pub v1: f64,
    /// yt [m].
    pub yt: f64,
    /// Vt [m/s].
    pub vt: f64,
    /// Initial interface [m].
    pub initial_jump_x: f64,
    /// Bed condition.
    pub slip: Slip,
    /// Only the inflow layer at t = 0.
    pub initially_dry: bool,
    /// Outflow buffer holds the tailwater level like a tailgate.
    pub weir: bool,
    /// A sluice gate over the inflow section, its lip at the inflow surface.
    pub gate: bool,
    /// Depth and velocity of the inflow layer when they differ from y1 and
    /// V1, which are then the stream at the drop (friction in between).
    pub inflow_layer: Option<(f64, f64)>,
    /// Level control of the outflow head (None: the head stays yt).
    pub tailgate: Option<GateSpec>,
}

/// The tailgate of a channel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GateSpec {
    /// Station distance upstream of the outflow section [m].
    pub station: f64,
    /// Integral time [s].
    pub response: f64,
    /// Hold the momentum depth (else the surface depth).
    pub momentum: bool,
    /// Raise the gate from below yt at the start.
    pub ramp: Option<TailgateRamp>,
    /// Half-width of the measuring window [m].
    pub window: f64,
    /// Depth held at the station [m] (None: yt).
    pub setpoint: Option<f64>,
    /// Proportional gain (None: integral control).
    pub gain: Option<f64>,
}

/// Build the channel into `scene`.
pub fn build(scene: &mut Scene, spec: &ChannelSpec) -> ChannelGeometry {
    let (dx, h, eos, g) = (scene.spacing, scene.h, scene.eos, scene.gravity);
    let step_height = if spec.step_x.is_some() { spec.step_height } else { 0.0 };
    let upper = step_height;
    let (layer_depth, layer_velocity) = spec.inflow_layer.unwrap_or((spec.y1, spec.v1));
    let inflow = Inflow {
        section_x: 0.0,
        bed: upper,
        depth: layer_depth,
        velocity: layer_velocity,
    };
    let tailgate = spec.tailgate.map(|gate| Tailgate {
        station_x: spec.length - 2.0 * h - gate.station,
        half_width: gate.window,
        target: gate.setpoint.unwrap_or(spec.yt),
        head: spec.yt,
        discharge: spec.vt * spec.yt,
        response_time: gate.response,
        gain: gate.gain,
        filter_time: 1.0,
        momentum: gate.momentum,
        ramp: gate.ramp,
    });
    let head = tailgate.map_or(spec.yt, |g| g.head_at(0.0));
    let outflow = Outflow {
        section_x: spec.length - 2.0 * h,
        width: 2.0 * h,
        bed: 0.0,
        depth: head,
        velocity: spec.vt * spec.yt / head,
        weir: spec.weir,
        tailgate,
    };
    let margin = inflow.width(dx, h) + 3.0 * h;
    let mut points = vec![Vec2::new(-margin, upper)];
    if let Some(xs) = spec.step_x {
        points.push(Vec2::new(xs, upper));
        points.push(Vec2::new(xs, 0.0));
    }
    points.push(Vec2::new(spec.length + 3.0 * h, 0.0));
    scene.walls.push(Wall {
        points,
        slip: spec.slip,
    });
    let top = spec.height.max(upper + 2.0 * spec.yt);
    if spec.gate {
        // Walked downwards, so the fluid (x > 0) is on the left. Free slip:
        // the gate's face friction plays no part in the jump.
        scene.walls.push(Wall {
            points: vec![Vec2::new(0.0, top), Vec2::new(0.0, upper + layer_depth)],
            slip: Slip::FreeSlip,
        });
    }

    // Inflow layer and the supercritical stream continuing it.
    for x in inflow.initial_columns(dx, h) {
        scene.particles.extend(inflow.column(x, dx, &eos, g));
    }
    scene.inflow = Some(inflow);
    scene.outflow = Some(outflow);
    scene.bounds = (Vec2::new(-margin - 0.1, -0.05), Vec2::new(spec.length + 0.1, top));
    let geometry = ChannelGeometry {
        x_inflow: 0.0,
        x_outflow: outflow.section_x,
        bed_lower: 0.0,
        step_x: spec.step_x,
        step_height,
        y1: spec.y1,
        v1: spec.v1,
        inflow_layer_depth: layer_depth,
        inflow_layer_velocity: layer_velocity,
        yt: spec.yt,
        vt: spec.vt,
        spacing: dx,
        h,
    };
    if spec.initially_dry {
        return geometry;
    }
    let jump_x = spec.initial_jump_x;
    let dxc = inflow.column_spacing(dx);
    let mut x = 0.5 * dxc;
    while x < jump_x {
        scene.particles.extend(inflow.column(x, dx, &eos, g));
        x += dxc;
    }
    // Tailwater: its surface at yt above the lower bed (or the upper one on
    // a flat bed); over the upper bed, upstream of a drop, it is yt - s deep.
    let tail_bed = if spec.step_x.is_some() { 0.0 } else { upper };
    let surface = tail_bed + spec.yt;
    let vel = Vec2::new(spec.vt, 0.0);
    match spec.step_x {
        Some(xs) if jump_x < xs => {
            fill_layer(
                &mut scene.particles,
                (jump_x, xs),
                upper,
                surface - upper,
                dx,
                vel,
                &eos,
                g,
            );
            fill_layer(
                &mut scene.particles,
                (xs, spec.length),
                tail_bed,
                spec.yt,
                dx,
                vel,
                &eos,
                g,
            );
        }
        _ => fill_layer(
            &mut scene.particles,
            (jump_x, spec.length),
            tail_bed,
            spec.yt,
            dx,
            vel,
            &eos,
            g,
        ),
    }
    geometry
}

/// Fill x in [x0, x1] above `bed` to `depth` with round(depth/dx) rows
/// spaced to fill the depth exactly and columns spaced dx^2/dy, moving at
/// `vel`, hydrostatic density.
#[allow(clippy::too_many_arguments)]
fn fill_layer(
    out: &mut Vec<ParticleInit>,
    (x0, x1): (f64, f64),
    bed: f64,
    depth: f64,
    dx: f64,
    vel: Vec2,
    eos: &LinearEos,
    gravity: Vec2,
) {
    let rows = ((depth / dx).round() as usize).max(1);
    let dy = depth / rows as f64;
    let dxc = dx * dx / dy;
    let cols = ((x1 - x0) / dxc).round() as usize;
    for i in 0..cols {
        for j in 0..rows {
            let y = bed + (j as f64 + 0.5) * dy;
            let rho = eos.density(eos.p0 + eos.rho0 * gravity.y.abs() * (bed + depth - y));
            out.push(ParticleInit {
                pos: Vec2::new(x0 + (i as f64 + 0.5) * dxc, y),
                vel,
                rho,
                mass: rho * dx * dx,
            });
        }
    }
}
