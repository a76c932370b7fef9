//! Helpers for the unit tests: write probe files, read outputs back.

use std::collections::HashMap;
use std::fs::File;
use std::path::Path;
use std::sync::Arc;

use arrow::array::{Array, ArrayRef, Float64Array, RecordBatch, StringArray};
use arrow::datatypes::{DataType, Field, Schema};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::arrow::ArrowWriter;
use parquet::file::properties::WriterProperties;
use parquet::format::KeyValue;

/// One row of a probes table.
pub struct Row {
    pub signal: String,
    pub d: Option<f64>,
    pub t: f64,
    pub value: f64,
}

impl Row {
    pub fn new(signal: &str, d: Option<f64>, t: f64, value: f64) -> Self {
        Self {
            signal: signal.to_string(),
            d,
            t,
            value,
        }
    }
}

/// Writes one batch with the given schema and key-value metadata.
pub fn write_batch_with_metadata(path: &Path, schema: Schema, columns: Vec<ArrayRef>, metadata: &[(&str, &str)]) {
    let batch = RecordBatch::try_new(Arc::new(schema), columns).unwrap();
    let props = WriterProperties::builder()
        .set_key_value_metadata(Some(
            metadata
                .iter()
                .map(|(k, v)| KeyValue::new(k.to_string(), v.to_string()))
                .collect(),
        ))
        .build();
    let mut w = ArrowWriter::try_new(File::create(path).unwrap(), batch.schema(), Some(props)).unwrap();
    w.write(&batch).unwrap();
    w.close().unwrap();
}

/// Writes one batch with the given schema.
pub fn write_batch(path: &Path, schema: Schema, columns: Vec<ArrayRef>) {
    write_batch_with_metadata(path, schema, columns, &[]);
}

/// Writes a contract-shaped probes table.
pub fn write_probes(path: &Path, rows: &[Row], metadata: &[(&str, &str)]) {
    let schema = Schema::new(vec![
        Field::new("signal", DataType::Utf8, false),
        Field::new("d", DataType::Float64, true),
        Field::new("t", DataType::Float64, false),
        Field::new("value", DataType::Float64, false),
    ]);
    let columns: Vec<ArrayRef> = vec![
        Arc::new(StringArray::from_iter_values(rows.iter().map(|r| &r.signal))),
        Arc::new(Float64Array::from_iter(rows.iter().map(|r| r.d))),
        Arc::new(Float64Array::from_iter_values(rows.iter().map(|r| r.t))),
        Arc::new(Float64Array::from_iter_values(rows.iter().map(|r| r.value))),
    ];
    write_batch_with_metadata(path, schema, columns, metadata);
}

/// A table read back, with its key-value metadata.
pub struct Table<R> {
    pub rows: Vec<R>,
    pub metadata: HashMap<String, String>,
}

fn read_batches(path: &Path) -> (Vec<RecordBatch>, HashMap<String, String>) {
    let builder = ParquetRecordBatchReaderBuilder::try_new(File::open(path).unwrap()).unwrap();
    let metadata = builder
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .into_iter()
        .flatten()
        .filter_map(|kv| Some((kv.key.clone(), kv.value.clone()?)))
        .collect();
    let batches = builder.build().unwrap().map(Result::unwrap).collect();
    (batches, metadata)
}

fn strings(b: &RecordBatch, name: &str) -> Vec<String> {
    let a = b.column_by_name(name).unwrap();
    let a = a.as_any().downcast_ref::<StringArray>().unwrap();
    (0..a.len()).map(|i| a.value(i).to_string()).collect()
}

fn floats(b: &RecordBatch, name: &str) -> Vec<Option<f64>> {
    let a = b.column_by_name(name).unwrap();
    let a = a.as_any().downcast_ref::<Float64Array>().unwrap();
    (0..a.len()).map(|i| (!a.is_null(i)).then(|| a.value(i))).collect()
}

/// `spectra.parquet` rows as (signal, d, f, amplitude).
pub fn read_spectra(path: &Path) -> Table<(String, Option<f64>, f64, f64)> {
    let (batches, metadata) = read_batches(path);
    let mut rows = Vec::new();
    for b in &batches {
        let (s, d, f, a) = (
            strings(b, "signal"),
            floats(b, "d"),
            floats(b, "f"),
            floats(b, "amplitude"),
        );
        for i in 0..b.num_rows() {
            rows.push((s[i].clone(), d[i], f[i].unwrap(), a[i].unwrap()));
        }
    }
    Table { rows, metadata }
}

/// `stats.parquet` rows as (quantity, signal, d, value).
pub fn read_stats(path: &Path) -> Table<(String, String, Option<f64>, f64)> {
    let (batches, metadata) = read_batches(path);
    let mut rows = Vec::new();
    for b in &batches {
        let (q, s, d, v) = (
            strings(b, "quantity"),
            strings(b, "signal"),
            floats(b, "d"),
            floats(b, "value"),
        );
        for i in 0..b.num_rows() {
            rows.push((q[i].clone(), s[i].clone(), d[i], v[i].unwrap()));
        }
    }
    Table { rows, metadata }
}
