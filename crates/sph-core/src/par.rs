//! How finely the parallel loops split. A fork-join of the rayon pool
//! costs about as much as a few thousand items of a loop that only copies
//! (waking the other worker included), so such a loop splits only into
//! pieces of [`LIGHT`] items or more: the image loops (copies from the
//! sources, a few hundred to a few thousand images) run on one thread on
//! a paper case and spread over all on the large dam breaks.
//!
//! Measured on T1 at 0.010 m with `sph-run --profile` (2 threads,
//! interleaved, three runs each): the turbulence phase, which copies nu_T,
//! k and eps to the images, fell from 57-94 to 41-44 us a step. The same
//! floor on the particle loops (predictor, corrector, packing) gave nothing
//! measurable on T1 and cost the 5k dam break 5 % (BENCHMARKS.md "Session
//! 21"): they keep rayon's adaptive split.

/// Fewest items per piece of a loop that copies (the image updates).
pub const LIGHT: usize = 4096;
