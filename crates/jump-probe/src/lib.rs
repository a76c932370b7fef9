//! # jump-probe
//!
//! Probe series of a hydraulic jump at an abrupt drop, from the particle
//! frames of an SPH run.
//!
//! Input: `frames.parquet` (DESIGN.md "File contracts"; [`frames_io`]) with
//! the scene geometry JSON under the key-value metadata key `geometry`,
//! whose `channel` object gives inflow and outflow positions, the bed and
//! drop, `y1`, `v1`, `yt`, the particle spacing and `h` ([`geometry`]).
//!
//! Output: `probes.parquet`, a long table `signal`, `d`, `t`, `value`
//! ([`output`]), with one row per signal per frame after the spin-up (`t`
//! is the simulated time):
//!
//! | signal | d | unit | what |
//! |---|---|---|---|
//! | `toe_x` | null | m | jump toe position (NaN in a frame without a toe) |
//! | `eta_up`, `eta_down` | null | m | free-surface elevation (absolute `y`, not a depth) at the upstream and downstream stations |
//! | `p` | d | Pa | bed pressure at `x = mean toe + d` |
//! | `u`, `v` | d | m/s | velocity 0.01 m above the bed at `x = mean toe + d` |
//! | `jump_type` | null | - | 0 = A-jump, 1 = wave jump, 2 = B-jump (absent with a flat bed) |
//! | `circulation` | null | m^2/s | `sum vort spacing^2` over the roller window beside the drop (negative: clockwise, the wave jump's bottom roller; absent with a flat bed) |
//! | `face_load` | null | - | the drop face's load over the B-jump limit's, `k` (absent with a flat bed) |
//!
//! Key-value metadata: `mean_toe_x`, `stations` (`{"eta_up": x, "eta_down": x}`),
//! `distances` and `probe_x` (JSON arrays), `spin_up` (applied) and
//! `spin_up_requested` \[s\], `run_label` (`A-jump`, `wave jump`, `B-jump`,
//! `A-wave`, `B-wave`, or `A-B`), `fraction_a_jump`, `fraction_wave_jump`,
//! `fraction_b_jump`, `alternations`, `case_name` (from the input),
//! `frames`, `frames_without_toe`, `units`, `method` (the thresholds), `source`.
//!
//! ## Methods (thresholds are named constants in the modules)
//! - SPH interpolation on a frame: Wendland C2 kernel with support `2h`,
//!   colour function with the nominal volume `spacing^2`, Shepard
//!   normalisation — [`field`], [`kernel`].
//! - Free surface `eta(x)`: the colour function `C = 0.5` along the vertical
//!   line through `x`, with spray (wet segments thinner than one spacing)
//!   dropped and voids up to two spacings bridged — [`surface`].
//! - Jump toe: on columns of width `spacing`, the first place downstream
//!   where the surface rises above half-way from the supercritical surface
//!   (`bed + y1`, below the drop the falling jet) to the tailwater surface
//!   (`bed_lower + yt`), traced back upstream to where the rise is 20 % —
//!   [`surface`].
//! - Stations: `eta_up` midway between inflow and mean toe, `eta_down` six
//!   tailwater depths downstream of the mean toe, both at least `2h` inside
//!   the fluid region — [`analysis`].
//! - Bed pressure: Shepard average, centred half a spacing above the bed,
//!   of the neighbours' pressures carried hydrostatically to the bed; `u`,
//!   `v`: Shepard averages 0.01 m above the bed — [`analysis`]. With
//!   `--bed RUN/bed.parquet` the same quantities come from sph-run's
//!   time-averaged bed probes instead (means over every step of each bed
//!   interval, 50 Hz by default, free of the acoustic noise a frame
//!   samples), at the bed file's row times — [`bed_io`].
//! - Jump type per frame: A-jump when the toe is more than `y1` upstream of
//!   the drop and the surface is raised over its edge; otherwise the sign of
//!   the circulation of the roller window (`4 yt` downstream of the drop's
//!   face): clockwise = wave jump, anti-clockwise = B-jump, with the
//!   near-bed velocity deciding weak cases; overall label from the
//!   debounced state sequence — [`jump_type`].
//! - Face load: the integral over the face's height of the pressure half a
//!   spacing downstream of it (Shepard average of the particles on the
//!   face's side, each pressure carried hydrostatically to the point), over
//!   the B-jump limit's hydrostatic load from the upstream surface —
//!   [`face_load`].
//!
//! Entry points: [`run`] (file to file) and [`analyse`] (any [`FrameSource`]).

pub mod analysis;
pub mod bed_io;
pub mod error;
pub mod face_load;
pub mod field;
pub mod frames_io;
pub mod geometry;
pub mod jump_type;
pub mod kernel;
pub mod output;
pub mod surface;

pub use analysis::{
    analyse, is_same_file, run, Analysis, Options, Probe, Stations, DEFAULT_DISTANCES, DEFAULT_SPIN_UP,
};
pub use bed_io::BedSeries;
pub use error::{Error, Result};
pub use field::{Field, Frame, Particle};
pub use frames_io::{open_frames, FrameSource, FramesFile, MemoryFrames};
pub use geometry::{Channel, GEOMETRY_KEY};
pub use jump_type::{JumpType, RunLabel, RunSummary};
pub use output::ProbeRow;

#[cfg(test)]
pub(crate) mod test_support;
