//! Reading and validating `frames.parquet`.
//!
//! The contract (DESIGN.md "File contracts"): one row per fluid particle
//! per frame, sorted by `t` then `id`; columns `t` \[s\], `id` u32, `x`, `y`
//! \[m\], `u`, `v` \[m/s\], `p` \[Pa\], `rho` \[kg/m^3\], `vort` \[1/s\]; optional
//! `k`, `eps`, `nu_t` (not used here). Key-value metadata: `case`,
//! `case_name`, version, `git_revision`, `units`, and [`GEOMETRY_KEY`] with
//! the scene geometry, whose `channel` object this stage needs
//! ([`crate::geometry`]).
//!
//! Checks, each refused with a one-line [`Error`] naming the file and the
//! column or key:
//! - every contract column is present; the float columns hold a floating
//!   type (Float16/32/64, converted to f64), `id` an integer type;
//! - no nulls; `t`, `x`, `y`, `u`, `v`, `p`, `vort` finite, `rho` finite
//!   and positive (in the frames that are used);
//! - `t` never decreases (a frame is the block of rows sharing one `t`);
//! - the geometry metadata is present and describes a channel;
//! - the file is complete parquet (a truncated file fails to decode).
//!
//! The file is read in passes: [`open_frames`] reads the schema, the
//! metadata and the `t` column; [`FrameSource::for_each_frame`] streams the
//! frames from a given time on, one at a time, so memory holds one frame.

use std::collections::BTreeMap;
use std::fs::File;
use std::path::{Path, PathBuf};

use arrow::array::{Array, ArrayRef, Float64Array};
use arrow::compute::cast;
use arrow::datatypes::{DataType, Schema};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::arrow::ProjectionMask;

use crate::error::{one_line, Error, Result};
use crate::field::{Frame, Particle};
use crate::geometry::{Channel, GEOMETRY_KEY};

/// The float columns read, in the order of [`Particle`] after `t`.
pub const FLOAT_COLUMNS: [&str; 8] = ["t", "x", "y", "u", "v", "p", "rho", "vort"];
/// The particle identifier column (validated, not read).
pub const ID_COLUMN: &str = "id";
/// Metadata key with the case name.
pub const CASE_NAME_KEY: &str = "case_name";

const BATCH_ROWS: usize = 65_536;

/// Anything that yields frames in time order.
pub trait FrameSource {
    /// The file (or label) the frames come from, for messages and metadata.
    fn source(&self) -> &Path;
    /// The frame times, increasing.
    fn times(&self) -> &[f64];
    /// Calls `f` on every frame with `t >= t_min`, in time order.
    fn for_each_frame(&self, t_min: f64, f: &mut dyn FnMut(&Frame) -> Result<()>) -> Result<()>;
}

/// Frames already in memory (tests, small hand-made inputs).
#[derive(Debug, Clone)]
pub struct MemoryFrames {
    pub label: PathBuf,
    pub frames: Vec<Frame>,
    times: Vec<f64>,
}

impl MemoryFrames {
    /// Wraps frames given in time order.
    pub fn new(label: impl Into<PathBuf>, frames: Vec<Frame>) -> Self {
        let times = frames.iter().map(|f| f.t).collect();
        Self {
            label: label.into(),
            frames,
            times,
        }
    }
}

impl FrameSource for MemoryFrames {
    fn source(&self) -> &Path {
        &self.label
    }

    fn times(&self) -> &[f64] {
        &self.times
    }

    fn for_each_frame(&self, t_min: f64, f: &mut dyn FnMut(&Frame) -> Result<()>) -> Result<()> {
        self.frames.iter().filter(|fr| fr.t >= t_min).try_for_each(f)
    }
}

/// An opened and validated `frames.parquet`.
#[derive(Debug, Clone)]
pub struct FramesFile {
    pub path: PathBuf,
    /// The channel from the geometry metadata.
    pub channel: Channel,
    /// The `case_name` metadata, if present.
    pub case_name: Option<String>,
    /// All key-value metadata (file entries first, then Arrow schema entries
    /// not already present).
    pub metadata: BTreeMap<String, String>,
    /// Distinct frame times, increasing.
    pub times: Vec<f64>,
    /// Number of rows.
    pub rows: usize,
}

pub(crate) fn not_parquet(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::NotParquet {
        path: path.to_path_buf(),
        message: one_line(e),
    }
}

pub(crate) fn builder(path: &Path) -> Result<ParquetRecordBatchReaderBuilder<File>> {
    let file = File::open(path).map_err(|error| Error::Open {
        path: path.to_path_buf(),
        error,
    })?;
    ParquetRecordBatchReaderBuilder::try_new(file).map_err(|e| not_parquet(path, e))
}

#[derive(Clone, Copy)]
enum Kind {
    Float,
    Integer,
}

impl Kind {
    fn expected(self) -> &'static str {
        match self {
            Kind::Float => "Float64",
            Kind::Integer => "UInt32",
        }
    }

    fn accepts(self, dt: &DataType) -> bool {
        match self {
            Kind::Float => dt.is_floating(),
            Kind::Integer => dt.is_integer(),
        }
    }
}

/// The contract columns in contract order.
const CONTRACT: [(&str, Kind); 9] = [
    ("t", Kind::Float),
    (ID_COLUMN, Kind::Integer),
    ("x", Kind::Float),
    ("y", Kind::Float),
    ("u", Kind::Float),
    ("v", Kind::Float),
    ("p", Kind::Float),
    ("rho", Kind::Float),
    ("vort", Kind::Float),
];

/// Checks the schema; returns the root index of each of [`FLOAT_COLUMNS`].
fn validate_schema(path: &Path, schema: &Schema) -> Result<[usize; 8]> {
    let mut float_index = [0usize; 8];
    for (name, kind) in CONTRACT {
        let (index, field) = schema.column_with_name(name).ok_or_else(|| Error::MissingColumn {
            path: path.to_path_buf(),
            column: name,
            expected: kind.expected(),
        })?;
        if !kind.accepts(field.data_type()) {
            return Err(Error::ColumnType {
                path: path.to_path_buf(),
                column: name,
                found: field.data_type().to_string(),
                expected: kind.expected(),
            });
        }
        if let Some(k) = FLOAT_COLUMNS.iter().position(|c| *c == name) {
            float_index[k] = index;
        }
    }
    Ok(float_index)
}

fn read_metadata(builder: &ParquetRecordBatchReaderBuilder<File>) -> BTreeMap<String, String> {
    let mut out: BTreeMap<String, String> = builder
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .into_iter()
        .flatten()
        .filter_map(|kv| Some((kv.key.clone(), kv.value.clone()?)))
        .collect();
    for (k, v) in builder.schema().metadata() {
        out.entry(k.clone()).or_insert_with(|| v.clone());
    }
    out
}

/// A float column of a batch as f64.
pub(crate) fn float_column(
    path: &Path,
    batch: &arrow::record_batch::RecordBatch,
    name: &'static str,
) -> Result<Float64Array> {
    let array: &ArrayRef = batch.column_by_name(name).ok_or_else(|| Error::MissingColumn {
        path: path.to_path_buf(),
        column: name,
        expected: "Float64",
    })?;
    let cast = cast(array, &DataType::Float64).map_err(|e| Error::ColumnType {
        path: path.to_path_buf(),
        column: name,
        found: format!("{} ({})", array.data_type(), one_line(e)),
        expected: "Float64",
    })?;
    Ok(cast
        .as_any()
        .downcast_ref::<Float64Array>()
        .expect("cast to Float64")
        .clone())
}

pub(crate) fn check_nulls(path: &Path, array: &Float64Array, name: &'static str, row0: usize) -> Result<()> {
    if array.null_count() == 0 {
        return Ok(());
    }
    let i = (0..array.len()).find(|&i| array.is_null(i)).unwrap_or(0);
    Err(Error::NullValue {
        path: path.to_path_buf(),
        column: name,
        row: row0 + i,
    })
}

/// Opens `path`, validates schema and metadata, and reads the frame times.
pub fn open_frames(path: &Path) -> Result<FramesFile> {
    let builder = builder(path)?;
    let schema = builder.schema().clone();
    let float_index = validate_schema(path, &schema)?;
    let metadata = read_metadata(&builder);
    let geometry = metadata.get(GEOMETRY_KEY).ok_or_else(|| Error::MissingMetadata {
        path: path.to_path_buf(),
        key: GEOMETRY_KEY.to_string(),
        hint: " (the scene geometry with its `channel` object, written by sph-run)",
    })?;
    let channel = Channel::from_geometry_json(geometry).map_err(|e| Error::BadMetadata {
        path: path.to_path_buf(),
        key: e.key,
        message: one_line(e.message),
    })?;
    let case_name = metadata.get(CASE_NAME_KEY).cloned();

    let mask = ProjectionMask::roots(builder.parquet_schema(), [float_index[0]]);
    let reader = builder
        .with_projection(mask)
        .with_batch_size(BATCH_ROWS)
        .build()
        .map_err(|e| not_parquet(path, e))?;
    let mut times = Vec::new();
    let mut previous = f64::NEG_INFINITY;
    let mut rows = 0usize;
    for batch in reader {
        let batch = batch.map_err(|e| not_parquet(path, e))?;
        let t = float_column(path, &batch, "t")?;
        check_nulls(path, &t, "t", rows)?;
        for (i, &ti) in t.values().iter().enumerate() {
            let row = rows + i;
            if !ti.is_finite() {
                return Err(Error::BadValue {
                    path: path.to_path_buf(),
                    column: "t",
                    row,
                    value: ti,
                    rule: "must be finite",
                });
            }
            if ti < previous {
                return Err(Error::Unsorted {
                    path: path.to_path_buf(),
                    row,
                    t: ti,
                    previous,
                });
            }
            if ti != previous {
                times.push(ti);
            }
            previous = ti;
        }
        rows += batch.num_rows();
    }
    Ok(FramesFile {
        path: path.to_path_buf(),
        channel,
        case_name,
        metadata,
        times,
        rows,
    })
}

impl FrameSource for FramesFile {
    fn source(&self) -> &Path {
        &self.path
    }

    fn times(&self) -> &[f64] {
        &self.times
    }

    fn for_each_frame(&self, t_min: f64, f: &mut dyn FnMut(&Frame) -> Result<()>) -> Result<()> {
        let path = self.path.as_path();
        let builder = builder(path)?;
        let float_index = validate_schema(path, &builder.schema().clone())?;
        let mask = ProjectionMask::roots(builder.parquet_schema(), float_index);
        let reader = builder
            .with_projection(mask)
            .with_batch_size(BATCH_ROWS)
            .build()
            .map_err(|e| not_parquet(path, e))?;
        let mut frame: Option<Frame> = None;
        let mut row0 = 0usize;
        for batch in reader {
            let batch = batch.map_err(|e| not_parquet(path, e))?;
            let n = batch.num_rows();
            let t = float_column(path, &batch, "t")?;
            if n == 0 || t.value(n - 1) < t_min {
                row0 += n;
                continue;
            }
            let mut cols = Vec::with_capacity(FLOAT_COLUMNS.len());
            for name in FLOAT_COLUMNS {
                let c = float_column(path, &batch, name)?;
                check_nulls(path, &c, name, row0)?;
                cols.push(c);
            }
            let value = |k: usize, i: usize| cols[k].value(i);
            for i in 0..n {
                let ti = value(0, i);
                if ti < t_min {
                    continue;
                }
                for (k, name) in FLOAT_COLUMNS.iter().enumerate().skip(1) {
                    let v = value(k, i);
                    let ok = if *name == "rho" {
                        v.is_finite() && v > 0.0
                    } else {
                        v.is_finite()
                    };
                    if !ok {
                        return Err(Error::BadValue {
                            path: path.to_path_buf(),
                            column: name,
                            row: row0 + i,
                            value: v,
                            rule: if *name == "rho" {
                                "must be finite and positive"
                            } else {
                                "must be finite"
                            },
                        });
                    }
                }
                if frame.as_ref().is_some_and(|fr| fr.t != ti) {
                    f(frame.as_ref().expect("checked"))?;
                    let fr = frame.as_mut().expect("checked");
                    fr.clear();
                    fr.t = ti;
                }
                frame.get_or_insert_with(|| Frame::new(ti)).push(Particle {
                    x: value(1, i),
                    y: value(2, i),
                    u: value(3, i),
                    v: value(4, i),
                    p: value(5, i),
                    rho: value(6, i),
                    vort: value(7, i),
                });
            }
            row0 += n;
        }
        if let Some(fr) = &frame {
            f(fr)?;
        }
        Ok(())
    }
}
