//! `DIR/checkpoint.bin`: everything a run needs to carry on from its last
//! checkpoint and end with the same bytes as a run never stopped.
//!
//! Format: the magic `SPHCKPT6`, then little-endian fields (vectors with a
//! u64 length first), then an FNV-1a 64 checksum of all bytes before it, so
//! a truncated or damaged file is refused, never half read. Written
//! atomically (temporary name, then rename).

use std::path::Path;

use anyhow::{bail, Context, Result};
use sph_core::{Kind, OpenState, ParticleInit, Particles, Real, SolverState, StepStats, TailgateState, Vec2};

const MAGIC: &[u8; 8] = b"SPHCKPT6";
/// The previous formats, still read: version 5 without the tailgate's
/// engagement time (read as long ago: the filter's memory is full), version
/// 4 also without `first_frame` (read as 0), version 3 also without
/// `started_from` (read as None), version 2 also without
/// `max_density_deviation` (read as 0).
const MAGIC_V5: &[u8; 8] = b"SPHCKPT5";
const MAGIC_V4: &[u8; 8] = b"SPHCKPT4";
const MAGIC_V3: &[u8; 8] = b"SPHCKPT3";
const MAGIC_V2: &[u8; 8] = b"SPHCKPT2";

/// File name of the checkpoint inside a run directory.
pub const FILE: &str = "checkpoint.bin";
/// File name of a finished run's last state (`--keep-final-state`): the
/// same format, read by `--start-from` only (a finished run does not resume).
pub const FINAL: &str = "final_state.bin";

/// A run's checkpoint: the runner's counters and the solver state.
#[derive(Debug, Clone, PartialEq)]
pub struct RunCheckpoint {
    /// Digest of the case text (a resumed run must run the same case).
    pub case_digest: u64,
    /// Digest of the solver sources of the build that wrote it
    /// (`runner::SOLVER_SOURCE`; before session 38, of its git revision): a
    /// resumed run of a build of other sources is allowed, with a warning.
    pub build_digest: u64,
    /// Index of the last frame written.
    pub frame: u64,
    /// Index of this run's first frame: 0, or past it for a branch.
    pub first_frame: u64,
    /// Complete frame parts on disk.
    pub parts: u32,
    /// Wall time of the step loop so far [s].
    pub loop_s: f64,
    /// Wall time of output so far [s].
    pub output_s: f64,
    /// Sums over the frames written: fluid particles, images, particle-steps.
    pub sums: [f64; 3],
    /// Outflow head per frame (t, head).
    pub outflow_head: Vec<(f64, f64)>,
    /// The run this one branched from (`--start-from`) and when, if it did.
    pub started_from: Option<String>,
    /// The solver.
    pub solver: SolverState,
}

/// FNV-1a 64 of `bytes`.
pub fn digest(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

#[derive(Default)]
struct Out(Vec<u8>);

impl Out {
    fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn f64s(&mut self, v: &[f64]) {
        self.u64(v.len() as u64);
        v.iter().for_each(|&x| self.f64(x));
    }
    fn opt(&mut self, v: Option<f64>) {
        self.u64(v.is_some() as u64);
        self.f64(v.unwrap_or(0.0));
    }
}

struct In<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl In<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8]> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len());
        let Some(end) = end else { bail!("truncated") };
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }
    fn u64(&mut self) -> Result<u64> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into()?))
    }
    fn f64(&mut self) -> Result<f64> {
        Ok(f64::from_le_bytes(self.take(8)?.try_into()?))
    }
    fn len(&mut self) -> Result<usize> {
        let n = self.u64()? as usize;
        if n > self.bytes.len() {
            bail!("corrupt length {n}");
        }
        Ok(n)
    }
    fn f64s(&mut self) -> Result<Vec<f64>> {
        let n = self.len()?;
        (0..n).map(|_| self.f64()).collect()
    }
    fn opt(&mut self) -> Result<Option<f64>> {
        let some = self.u64()? != 0;
        let v = self.f64()?;
        Ok(some.then_some(v))
    }
}

fn pairs(v: &[Vec2]) -> Vec<f64> {
    v.iter().flat_map(|x| [x.x, x.y]).collect()
}

fn unpairs(v: Vec<f64>) -> Result<Vec<Vec2>> {
    if !v.len().is_multiple_of(2) {
        bail!("odd vector length");
    }
    Ok(v.chunks(2).map(|c| Vec2::new(c[0], c[1])).collect())
}

/// The real particles from their columns (all of length n).
#[allow(clippy::too_many_arguments)]
fn particles_from(
    pos: Vec<Vec2>,
    vel: Vec<Vec2>,
    [rho, p, mass, nu_t, k, eps]: [Vec<f64>; 6],
    id: Vec<u32>,
    kind: Vec<Kind>,
) -> Result<Particles> {
    let n = pos.len();
    let lengths = [
        vel.len(),
        rho.len(),
        p.len(),
        mass.len(),
        nu_t.len(),
        k.len(),
        eps.len(),
        id.len(),
        kind.len(),
    ];
    if lengths.iter().any(|&l| l != n) {
        bail!("particle arrays of different lengths");
    }
    let mut out = Particles::default();
    for i in 0..n {
        let init = ParticleInit {
            pos: pos[i],
            vel: vel[i],
            rho: rho[i],
            mass: mass[i],
        };
        out.push_real_kind(init, id[i], p[i], kind[i]);
    }
    out.nu_t = nu_t;
    out.k = k;
    out.eps = eps;
    Ok(out)
}

impl RunCheckpoint {
    /// Serialise.
    pub fn encode(&self) -> Vec<u8> {
        let mut o = Out::default();
        o.0.extend_from_slice(MAGIC);
        o.u64(self.case_digest);
        o.u64(self.build_digest);
        o.u64(self.frame);
        o.u64(self.parts as u64);
        o.f64(self.loop_s);
        o.f64(self.output_s);
        self.sums.iter().for_each(|&x| o.f64(x));
        o.f64s(&self.outflow_head.iter().flat_map(|&(a, b)| [a, b]).collect::<Vec<_>>());
        // started_from: a presence flag, then the length and the UTF-8 bytes.
        o.u64(self.started_from.is_some() as u64);
        if let Some(text) = &self.started_from {
            o.u64(text.len() as u64);
            o.0.extend_from_slice(text.as_bytes());
        }
        o.u64(self.first_frame);
        let s = &self.solver;
        o.f64(s.time);
        let st = &s.stats;
        for v in [
            st.steps,
            st.rebuilds,
            st.wall_pushes,
            st.wall_contacts,
            st.spray_resets,
            st.created,
            st.removed,
        ] {
            o.u64(v);
        }
        o.f64(st.dt_min);
        o.f64(st.dt_max);
        o.f64(st.max_density_deviation);
        let p = &s.particles;
        o.f64s(&pairs(&p.pos));
        o.f64s(&pairs(&p.vel));
        for v in [&p.rho, &p.p, &p.mass, &p.nu_t, &p.k, &p.eps] {
            o.f64s(v);
        }
        o.u64(p.id.len() as u64);
        p.id.iter().for_each(|&i| o.u64(i as u64));
        o.u64(p.kind.len() as u64);
        o.0.extend(p.kind.iter().map(|k| k.code()));
        let op = &s.open;
        o.f64(op.last_column_x);
        o.u64(op.next_id as u64);
        o.u64(op.created);
        o.u64(op.removed);
        o.opt(op.outflow_head.map(|h| h.0));
        o.opt(op.outflow_head.map(|h| h.1));
        o.opt(op.tailgate.filtered);
        o.f64(op.tailgate.last_time);
        o.f64(op.tailgate.engaged_at);
        let sum = digest(&o.0);
        o.u64(sum);
        o.0
    }

    /// Parse (None for the reason it is not a valid checkpoint).
    pub fn decode(bytes: &[u8]) -> Result<Self> {
        if bytes.len() < MAGIC.len() + 8 {
            bail!("not a checkpoint (too short)");
        }
        let version = match &bytes[..8] {
            m if m == MAGIC => 6,
            m if m == MAGIC_V5 => 5,
            m if m == MAGIC_V4 => 4,
            m if m == MAGIC_V3 => 3,
            m if m == MAGIC_V2 => 2,
            _ => bail!("not a checkpoint (bad magic)"),
        };
        let (body, tail) = bytes.split_at(bytes.len() - 8);
        if digest(body) != u64::from_le_bytes(tail.try_into()?) {
            bail!("checksum mismatch (truncated or damaged)");
        }
        let mut i = In { bytes: body, at: 8 };
        let case_digest = i.u64()?;
        let build_digest = i.u64()?;
        let frame = i.u64()?;
        let parts = i.u64()? as u32;
        let loop_s = i.f64()?;
        let output_s = i.f64()?;
        let sums = [i.f64()?, i.f64()?, i.f64()?];
        let heads = i.f64s()?;
        let outflow_head = heads.chunks(2).map(|c| (c[0], c[1])).collect();
        let started_from = match version {
            5.. if i.u64()? == 1 => {
                let n = i.len()?;
                Some(String::from_utf8(i.take(n)?.to_vec()).context("started_from: not UTF-8")?)
            }
            // Version 4 wrote the length + 1, 0 for none.
            4 => match i.u64()? {
                0 => None,
                n => Some(String::from_utf8(i.take(n as usize - 1)?.to_vec()).context("started_from: not UTF-8")?),
            },
            _ => None,
        };
        let first_frame = if version >= 5 { i.u64()? } else { 0 };
        let time = i.f64()?;
        let mut u = [0u64; 7];
        for v in &mut u {
            *v = i.u64()?;
        }
        let stats = StepStats {
            steps: u[0],
            rebuilds: u[1],
            wall_pushes: u[2],
            wall_contacts: u[3],
            spray_resets: u[4],
            created: u[5],
            removed: u[6],
            dt_min: i.f64()?,
            dt_max: i.f64()?,
            max_density_deviation: if version == 2 { 0.0 } else { i.f64()? },
        };
        let pos = unpairs(i.f64s()?)?;
        let vel = unpairs(i.f64s()?)?;
        let columns = [i.f64s()?, i.f64s()?, i.f64s()?, i.f64s()?, i.f64s()?, i.f64s()?];
        let n_id = i.len()?;
        let id = (0..n_id)
            .map(|_| i.u64().map(|v| v as u32))
            .collect::<Result<Vec<_>>>()?;
        let n_kind = i.len()?;
        let kind = i
            .take(n_kind)?
            .iter()
            .map(|&c| Kind::from_code(c).context("bad particle kind"))
            .collect::<Result<Vec<_>>>()?;
        let last_column_x = i.f64()?;
        let next_id = i.u64()? as u32;
        let (created, removed) = (i.u64()?, i.u64()?);
        let head = i.opt()?;
        let head_velocity = i.opt()?;
        let filtered = i.opt()?;
        let last_time = i.f64()?;
        let engaged_at = if version >= 6 { i.f64()? } else { Real::NEG_INFINITY };
        if i.at != body.len() {
            bail!("trailing bytes");
        }
        let particles = particles_from(pos, vel, columns, id, kind)?;
        Ok(Self {
            case_digest,
            build_digest,
            frame,
            first_frame,
            parts,
            loop_s,
            output_s,
            sums,
            outflow_head,
            started_from,
            solver: SolverState {
                time,
                stats,
                particles,
                open: OpenState {
                    last_column_x,
                    next_id,
                    created,
                    removed,
                    outflow_head: head.zip(head_velocity),
                    tailgate: TailgateState {
                        filtered,
                        last_time,
                        engaged_at,
                    },
                },
            },
        })
    }

    /// Write to `dir/checkpoint.bin` atomically.
    pub fn save(&self, dir: &Path) -> Result<()> {
        self.save_as(&dir.join(FILE))
    }

    /// Write to `path` atomically.
    pub fn save_as(&self, path: &Path) -> Result<()> {
        crate::atomic::write(path, &self.encode())
    }

    /// Read `dir/checkpoint.bin` (Ok(None) if there is none).
    pub fn load(dir: &Path) -> Result<Option<Self>> {
        Self::load_file(&dir.join(FILE))
    }

    /// Read `path` (Ok(None) if there is none).
    pub fn load_file(path: &Path) -> Result<Option<Self>> {
        let bytes = match std::fs::read(path) {
            Ok(b) => b,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(e).with_context(|| format!("{}: cannot read", path.display())),
        };
        Self::decode(&bytes)
            .map(Some)
            .with_context(|| format!("{}: not a usable checkpoint", path.display()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> RunCheckpoint {
        RunCheckpoint {
            case_digest: 42,
            build_digest: 43,
            frame: 7,
            first_frame: 3,
            parts: 2,
            loop_s: 1.5,
            output_s: 0.25,
            sums: [1.0, 2.0, 3.0],
            outflow_head: vec![(0.0, 0.16), (0.1, 0.161)],
            started_from: Some("runs/T1 at t = 0.5 s".to_string()),
            solver: SolverState {
                time: 0.7,
                stats: StepStats {
                    steps: 10,
                    dt_min: 1e-4,
                    dt_max: 2e-4,
                    rebuilds: 3,
                    wall_pushes: 0,
                    wall_contacts: 1,
                    spray_resets: 2,
                    created: 5,
                    removed: 4,
                    max_density_deviation: 0.0125,
                },
                particles: particles_from(
                    vec![Vec2::new(0.1, 0.2), Vec2::new(0.3, f64::MIN_POSITIVE)],
                    vec![Vec2::new(1.0, -1.0), Vec2::new(0.0, 1e-300)],
                    [
                        vec![1000.0, 1000.5],
                        vec![0.0, 450.0],
                        vec![0.1, 0.1],
                        vec![0.0, 1e-5],
                        vec![0.0, 0.0],
                        vec![0.0, 0.0],
                    ],
                    vec![3, u32::MAX],
                    vec![Kind::Fluid, Kind::Outflow],
                )
                .unwrap(),
                open: OpenState {
                    last_column_x: -0.01,
                    next_id: 9,
                    created: 5,
                    removed: 4,
                    outflow_head: Some((0.16, 0.4)),
                    tailgate: TailgateState {
                        filtered: Some(0.159),
                        last_time: 0.6,
                        engaged_at: 0.25,
                    },
                },
            },
        }
    }

    #[test]
    fn round_trip_is_exact() {
        let c = sample();
        assert_eq!(RunCheckpoint::decode(&c.encode()).unwrap(), c);
        let plain = RunCheckpoint {
            started_from: None,
            ..sample()
        };
        assert_eq!(RunCheckpoint::decode(&plain.encode()).unwrap(), plain);
    }

    /// Version-3 files (the study's runs of session 14 write them),
    /// version-4 ones (session 17's first branches) and version-5 ones
    /// (sessions 18-34) read as the same checkpoint without the fields they
    /// lack.
    #[test]
    fn older_versions_are_read() {
        let mut c = RunCheckpoint {
            started_from: None,
            first_frame: 0,
            ..sample()
        };
        c.solver.open.tailgate.engaged_at = Real::NEG_INFINITY;
        let v6 = c.encode();
        // v5 lacks the engagement time, the last field before the checksum.
        let v5 = [&v6[..v6.len() - 16], &v6[v6.len() - 8..]].concat();
        // After the heads: v5 has the flag 0 and first_frame 0 (two u64),
        // v4 a single 0 (no started_from), v3 nothing.
        let at = 8 + 8 * 9 + 8 * (1 + 2 * c.outflow_head.len());
        assert_eq!(&v5[at..at + 16], &[0u8; 16]);
        let with = |magic: &[u8; 8], middle: &[u8]| {
            let mut b = [magic.as_slice(), &v5[8..at], middle, &v5[at + 16..v5.len() - 8]].concat();
            let sum = digest(&b);
            b.extend_from_slice(&sum.to_le_bytes());
            b
        };
        assert_eq!(RunCheckpoint::decode(&with(MAGIC_V5, &[0u8; 16])).unwrap(), c);
        assert_eq!(RunCheckpoint::decode(&with(MAGIC_V3, &[])).unwrap(), c);
        assert_eq!(RunCheckpoint::decode(&with(MAGIC_V4, &[0u8; 8])).unwrap(), c);
        let text = "runs/T1 at t = 0.5 s";
        let v4_from = [(text.len() as u64 + 1).to_le_bytes().as_slice(), text.as_bytes()].concat();
        let branched = RunCheckpoint {
            started_from: Some(text.to_string()),
            ..c.clone()
        };
        assert_eq!(RunCheckpoint::decode(&with(MAGIC_V4, &v4_from)).unwrap(), branched);
    }

    #[test]
    fn truncated_or_damaged_files_are_refused() {
        let bytes = sample().encode();
        for cut in [0, 5, 8, bytes.len() / 2, bytes.len() - 1] {
            assert!(RunCheckpoint::decode(&bytes[..cut]).is_err(), "cut at {cut}");
        }
        let mut bad = bytes.clone();
        bad[40] ^= 1;
        let e = RunCheckpoint::decode(&bad).unwrap_err().to_string();
        assert!(e.contains("checksum"), "{e}");
    }
}
