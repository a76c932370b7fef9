//! sph-core's integration tests, one module per behaviour, in one test
//! binary: one link instead of one per file, and libtest spreads all of
//! them over the cores at once.

mod behind_wall;
mod density_relaxation;
mod probe_rows;
mod spray;
mod step_tank;
mod turbulence;
mod wall_function;
