//! ParaView output: one ASCII `.vtu` (unstructured grid of vertices) per
//! frame and a `.pvd` collection indexing them by time.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use sph_core::Simulation;

/// Collects frames and writes the `.pvd` index at the end.
pub struct VtkSeries {
    dir: PathBuf,
    entries: Vec<(f64, String)>,
    vort: Vec<f64>,
}

impl VtkSeries {
    /// Frames go to `dir/vtk/`; the frames `written` (at `interval` up to
    /// `end`) are already there: a resumed run's, from 0 or from a branch's
    /// first frame on.
    pub fn new(dir: &Path, written: std::ops::Range<usize>, interval: f64, end: f64) -> Result<Self> {
        let dir = dir.join("vtk");
        std::fs::create_dir_all(&dir).with_context(|| format!("{}: cannot create", dir.display()))?;
        let entries = written
            .map(|k| ((k as f64 * interval).min(end), frame_name(k)))
            .collect();
        Ok(Self {
            dir,
            entries,
            vort: Vec::new(),
        })
    }

    /// Write the current state as `frame_NNNNN.vtu`.
    pub fn write_frame(&mut self, sim: &Simulation) -> Result<()> {
        let p = sim.particles();
        let n = p.n_real;
        sim.vorticity(&mut self.vort);
        let mut s = String::with_capacity(n * 120);
        s.push_str("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n");
        let _ = writeln!(s, "<Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">");
        s.push_str("<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
        for x in &p.pos[..n] {
            let _ = writeln!(s, "{} {} 0", x.x, x.y);
        }
        s.push_str(
            "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n",
        );
        for i in 0..n {
            let _ = write!(s, "{i} ");
        }
        s.push_str("\n</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n");
        for i in 0..n {
            let _ = write!(s, "{} ", i + 1);
        }
        s.push_str("\n</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
        for _ in 0..n {
            s.push_str("1 ");
        }
        s.push_str("\n</DataArray>\n</Cells>\n<PointData Scalars=\"p\" Vectors=\"velocity\">\n");
        s.push_str("<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n");
        for v in &p.vel[..n] {
            let _ = writeln!(s, "{} {} 0", v.x, v.y);
        }
        s.push_str("</DataArray>\n");
        let mut scalar = |name: &str, values: &mut dyn Iterator<Item = String>| {
            let _ = writeln!(s, "<DataArray type=\"Float64\" Name=\"{name}\" format=\"ascii\">");
            for v in values {
                s.push_str(&v);
                s.push('\n');
            }
            s.push_str("</DataArray>\n");
        };
        scalar("p", &mut p.p[..n].iter().map(|v| v.to_string()));
        scalar("rho", &mut p.rho[..n].iter().map(|v| v.to_string()));
        scalar("vort", &mut self.vort.iter().map(|v| v.to_string()));
        scalar("id", &mut p.id[..n].iter().map(|v| v.to_string()));
        s.push_str("</PointData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
        let name = frame_name(self.entries.len());
        crate::atomic::write(&self.dir.join(&name), s.as_bytes())?;
        self.entries.push((sim.time(), name));
        Ok(())
    }

    /// Write `dir/frames.pvd` listing every frame.
    pub fn finish(self, dir: &Path) -> Result<()> {
        let mut s =
            String::from("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n");
        for (t, name) in &self.entries {
            let _ = writeln!(
                s,
                "<DataSet timestep=\"{t}\" group=\"\" part=\"0\" file=\"vtk/{name}\"/>"
            );
        }
        s.push_str("</Collection>\n</VTKFile>\n");
        crate::atomic::write(&dir.join("frames.pvd"), s.as_bytes())
    }
}

fn frame_name(k: usize) -> String {
    format!("frame_{k:05}.vtu")
}
