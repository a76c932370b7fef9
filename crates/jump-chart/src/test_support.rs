//! Test helpers: reading figures back as XML and writing small Parquet fixtures.

use std::fs::File;
use std::path::Path;
use std::sync::Arc;

use crate::svg::hex;
use arrow::array::{ArrayRef, Float64Array, RecordBatch, StringArray, UInt32Array};
use arrow::datatypes::{Field, Schema};
use parquet::arrow::ArrowWriter;
use parquet::file::properties::WriterProperties;
use parquet::format::KeyValue;
use plotters::style::RGBColor;

/// An SVG document, checked to parse as XML.
pub struct Svg(pub String);

impl Svg {
    pub fn parse(text: String) -> Svg {
        roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("not XML: {e}"));
        Svg(text)
    }

    pub fn read(path: &Path) -> Svg {
        Svg::parse(std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())))
    }

    fn with_doc<T>(&self, f: impl FnOnce(&roxmltree::Document) -> T) -> T {
        f(&roxmltree::Document::parse(&self.0).unwrap())
    }

    /// The document's `<title>`.
    pub fn title(&self) -> String {
        self.with_doc(|d| {
            d.descendants()
                .find(|n| n.has_tag_name("title"))
                .and_then(|n| n.text())
                .unwrap_or("")
                .to_string()
        })
    }

    /// The trimmed content of every `<text>`.
    pub fn texts(&self) -> Vec<String> {
        self.with_doc(|d| {
            d.descendants()
                .filter(|n| n.has_tag_name("text"))
                .map(|n| n.text().unwrap_or("").trim().to_string())
                .collect()
        })
    }

    /// The title is both the document title and drawn text.
    pub fn assert_title(&self, title: &str) {
        assert_eq!(self.title(), title);
        self.assert_text(title);
    }

    pub fn assert_text(&self, text: &str) {
        let texts = self.texts();
        assert!(texts.iter().any(|t| t == text), "no text {text:?} in {texts:?}");
    }

    /// Number of elements named `tag`.
    pub fn count(&self, tag: &str) -> usize {
        self.with_doc(|d| d.descendants().filter(|n| n.has_tag_name(tag)).count())
    }

    /// Point counts of every `<polyline>`.
    pub fn polylines(&self) -> Vec<usize> {
        self.with_doc(|d| {
            d.descendants()
                .filter(|n| n.has_tag_name("polyline"))
                .map(|n| n.attribute("points").unwrap_or("").split_whitespace().count())
                .collect()
        })
    }

    pub fn polylines_with_at_least(&self, points: usize) -> usize {
        self.polylines().into_iter().filter(|&n| n >= points).count()
    }

    /// Point counts of the `<polyline>`s stroked in `colour`, ascending.
    pub fn polylines_coloured(&self, colour: RGBColor) -> Vec<usize> {
        let hex = hex(colour);
        let mut counts: Vec<usize> = self.with_doc(|d| {
            d.descendants()
                .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke") == Some(&hex))
                .map(|n| n.attribute("points").unwrap_or("").split_whitespace().count())
                .collect()
        });
        counts.sort_unstable();
        counts
    }

    /// Dots drawn as zero-length strokes: one `M` move in the `d` of a
    /// `<path>` each.
    pub fn dots(&self) -> usize {
        self.dots_where(|_| true)
    }

    /// Dots (see [`Svg::dots`]) of the stroke `colour`.
    pub fn dots_coloured(&self, colour: RGBColor) -> usize {
        let hex = hex(colour);
        self.dots_where(|n| n.attribute("stroke") == Some(&hex))
    }

    fn dots_where(&self, keep: impl Fn(&roxmltree::Node) -> bool) -> usize {
        self.with_doc(|d| {
            d.descendants()
                .filter(|n| n.has_tag_name("path") && keep(n))
                .map(|n| n.attribute("d").unwrap_or("").matches('M').count())
                .sum()
        })
    }

    /// `<circle>` elements filled with `colour`.
    pub fn circles_coloured(&self, colour: RGBColor) -> usize {
        let hex = hex(colour);
        self.with_doc(|d| {
            d.descendants()
                .filter(|n| n.has_tag_name("circle") && n.attribute("fill") == Some(&hex))
                .count()
        })
    }

    /// Elements whose fill or stroke is `colour`.
    pub fn count_coloured(&self, colour: RGBColor) -> usize {
        let hex = hex(colour);
        self.with_doc(|d| {
            d.descendants()
                .filter(|n| n.is_element() && !n.has_tag_name("text"))
                .filter(|n| n.attribute("fill") == Some(&hex) || n.attribute("stroke") == Some(&hex))
                .count()
        })
    }
}

/// A column of a fixture.
pub enum Col {
    Text(Vec<&'static str>),
    Number(Vec<f64>),
    Nullable(Vec<Option<f64>>),
    Id(Vec<u32>),
}

/// Writes a Parquet file with `columns` and key-value `metadata`.
pub fn write_parquet(path: &Path, columns: Vec<(&str, Col)>, metadata: &[(&str, &str)]) {
    let mut fields = Vec::new();
    let mut arrays: Vec<ArrayRef> = Vec::new();
    for (name, col) in columns {
        let array: ArrayRef = match col {
            Col::Text(v) => Arc::new(StringArray::from(v)),
            Col::Number(v) => Arc::new(Float64Array::from(v)),
            Col::Nullable(v) => Arc::new(Float64Array::from(v)),
            Col::Id(v) => Arc::new(UInt32Array::from(v)),
        };
        fields.push(Field::new(name, array.data_type().clone(), true));
        arrays.push(array);
    }
    let batch = RecordBatch::try_new(Arc::new(Schema::new(fields)), arrays).unwrap();
    let props = WriterProperties::builder()
        .set_key_value_metadata(Some(
            metadata
                .iter()
                .map(|(k, v)| KeyValue::new(k.to_string(), v.to_string()))
                .collect(),
        ))
        .build();
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).unwrap();
    }
    let mut w = ArrowWriter::try_new(File::create(path).unwrap(), batch.schema(), Some(props)).unwrap();
    w.write(&batch).unwrap();
    w.close().unwrap();
}

/// Rows of a long table `(signal, d, x, y)`: probes (x = t, y = value) or
/// spectra (x = f, y = amplitude).
pub type LongRows = Vec<(&'static str, Option<f64>, f64, f64)>;

/// Writes a probes or spectra table with the given column names for x and y.
pub fn write_long(path: &Path, rows: &LongRows, x: &str, y: &str, metadata: &[(&str, &str)]) {
    write_parquet(
        path,
        vec![
            ("signal", Col::Text(rows.iter().map(|r| r.0).collect())),
            ("d", Col::Nullable(rows.iter().map(|r| r.1).collect())),
            (x, Col::Number(rows.iter().map(|r| r.2).collect())),
            (y, Col::Number(rows.iter().map(|r| r.3).collect())),
        ],
        metadata,
    );
}

/// Writes a stats table from `(quantity, signal, d, value)` rows.
pub fn write_stats(path: &Path, rows: &[(&'static str, &'static str, Option<f64>, f64)]) {
    write_parquet(
        path,
        vec![
            ("quantity", Col::Text(rows.iter().map(|r| r.0).collect())),
            ("signal", Col::Text(rows.iter().map(|r| r.1).collect())),
            ("d", Col::Nullable(rows.iter().map(|r| r.2).collect())),
            ("value", Col::Number(rows.iter().map(|r| r.3).collect())),
        ],
        &[],
    );
}

/// A probes table: `toe_x`, `eta_up`, `eta_down`, `jump_type`,
/// `circulation`, `face_load` and p, u, v
/// at each of `stations`, `n` samples at 10 Hz.
pub fn probes_rows(stations: &[f64], n: usize) -> LongRows {
    let mut rows = Vec::new();
    for i in 0..n {
        let t = i as f64 / 10.0;
        let w = (2.0 * std::f64::consts::PI * 0.1 * t).sin();
        rows.push(("toe_x", None, t, 0.5 + 0.05 * w));
        rows.push(("eta_up", None, t, 0.07 + 0.01 * w));
        rows.push(("eta_down", None, t, 0.16 - 0.01 * w));
        rows.push(("jump_type", None, t, if w > 0.0 { 1.0 } else { 2.0 }));
        rows.push(("circulation", None, t, -0.3 * w));
        rows.push(("face_load", None, t, 1.2 + 0.3 * w));
        for &d in stations {
            rows.push(("p", Some(d), t, 1500.0 + 50.0 * w));
            rows.push(("u", Some(d), t, 0.4 - 0.1 * w));
            rows.push(("v", Some(d), t, 0.02 * w));
        }
    }
    rows
}
