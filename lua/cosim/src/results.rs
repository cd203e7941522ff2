//! Result tables as files: CSV as fmpy writes it, and Parquet (arrow-rs) with each
//! column's unit and description as field metadata and the run's facts as key-value
//! metadata. A trial and a script's own table (a campaign's per-trial summary) are
//! both written from one borrowed view of their columns.

use arrow_array::{ArrayRef, Float64Array, Int64Array, RecordBatch, StringArray};
use arrow_schema::{DataType, Field as ArrowField, Schema};
use std::collections::HashMap;
use std::sync::Arc;

/// A column's values, borrowed.
#[derive(Clone, Copy)]
pub enum Values<'a> {
    Real(&'a [f64]),
    /// Integer, Enumeration and Boolean values (held as f64, exact below 2^53).
    Whole(&'a [f64]),
    Text(&'a [String]),
}

impl Values<'_> {
    fn len(&self) -> usize {
        match self {
            Values::Real(v) | Values::Whole(v) => v.len(),
            Values::Text(v) => v.len(),
        }
    }
}

/// One column of a result table.
#[derive(Clone, Copy)]
pub struct Field<'a> {
    pub name: &'a str,
    pub values: Values<'a>,
    pub unit: Option<&'a str>,
    pub description: Option<&'a str>,
}

fn rows(fields: &[Field]) -> Result<usize, String> {
    let n = fields.first().map_or(0, |f| f.values.len());
    match fields.iter().find(|f| f.values.len() != n) {
        Some(f) => Err(format!(
            "column '{}' has {} values where '{}' has {n}: a table's columns have one length",
            f.name,
            f.values.len(),
            fields[0].name
        )),
        None => Ok(n),
    }
}

/// A header of names, then one row per sample; Reals in shortest round-trip
/// decimals, whole numbers as integers, texts quoted.
pub fn csv(fields: &[Field]) -> Result<String, String> {
    let n = rows(fields)?;
    let mut out = String::with_capacity(n * fields.len() * 20);
    let header: Vec<String> = fields.iter().map(|f| quoted_if_needed(f.name)).collect();
    out.push_str(&header.join(","));
    out.push('\n');
    // Shortest round-trip decimals by Żmij, several times faster than std's.
    let mut number = zmij::Buffer::new();
    for i in 0..n {
        for (k, field) in fields.iter().enumerate() {
            if k > 0 {
                out.push(',');
            }
            match field.values {
                Values::Real(v) => out.push_str(number.format(v[i])),
                Values::Whole(v) => out.push_str(&(v[i] as i64).to_string()),
                Values::Text(v) => {
                    out.push('"');
                    out.push_str(&v[i].replace('"', "\"\""));
                    out.push('"');
                }
            }
        }
        out.push('\n');
    }
    Ok(out)
}

/// A header name as CSV needs it: quoted when it holds a comma, a quote or a line break.
fn quoted_if_needed(name: &str) -> String {
    if name.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", name.replace('"', "\"\""))
    } else {
        name.to_string()
    }
}

/// The table as a Parquet file's bytes: one row group, no compression (every reader
/// reads it), Reals as float64, whole numbers as int64, texts as UTF-8. `metadata`
/// goes into the file's key-value metadata.
pub fn parquet(fields: &[Field], metadata: &[(String, String)]) -> Result<Vec<u8>, String> {
    rows(fields)?;
    let schema_fields: Vec<ArrowField> = fields
        .iter()
        .map(|f| {
            let ty = match f.values {
                Values::Real(_) => DataType::Float64,
                Values::Whole(_) => DataType::Int64,
                Values::Text(_) => DataType::Utf8,
            };
            let about = [("unit", f.unit), ("description", f.description)];
            let about: HashMap<String, String> =
                about.into_iter().filter_map(|(k, v)| Some((k.to_string(), v?.to_string()))).collect();
            ArrowField::new(f.name, ty, false).with_metadata(about)
        })
        .collect();
    let schema =
        Arc::new(Schema::new_with_metadata(schema_fields, metadata.iter().cloned().collect::<HashMap<_, _>>()));
    let arrays: Vec<ArrayRef> = fields
        .iter()
        .map(|f| -> ArrayRef {
            match f.values {
                Values::Real(v) => Arc::new(Float64Array::from(v.to_vec())),
                Values::Whole(v) => Arc::new(Int64Array::from_iter_values(v.iter().map(|&x| x as i64))),
                Values::Text(v) => Arc::new(StringArray::from_iter_values(v.iter())),
            }
        })
        .collect();
    let batch = RecordBatch::try_new(schema.clone(), arrays).map_err(|e| format!("Parquet: {e}"))?;
    let mut bytes = Vec::new();
    let mut writer =
        parquet::arrow::ArrowWriter::try_new(&mut bytes, schema, None).map_err(|e| format!("Parquet: {e}"))?;
    writer.write(&batch).map_err(|e| format!("Parquet: {e}"))?;
    writer.close().map_err(|e| format!("Parquet: {e}"))?;
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;

    #[test]
    fn parquet_keeps_values_units_and_metadata() {
        let (x, k, s) =
            (vec![0.1, -2.5e-300, f64::MAX], vec![1.0, 0.0, -7.0], vec!["a".to_string(), "\"b\"".into(), "".into()]);
        let fields = [
            Field { name: "x", values: Values::Real(&x), unit: Some("rad"), description: Some("angle") },
            Field { name: "k", values: Values::Whole(&k), unit: None, description: None },
            Field { name: "s", values: Values::Text(&s), unit: None, description: Some("label") },
        ];
        let bytes = parquet(&fields, &[("cosim.version".into(), "9".into())]).unwrap();
        let reader = ParquetRecordBatchReaderBuilder::try_new(bytes::Bytes::from(bytes)).unwrap();
        let schema = reader.schema().clone();
        assert_eq!(schema.metadata()["cosim.version"], "9");
        assert_eq!(schema.field(0).metadata()["unit"], "rad");
        assert_eq!(schema.field(2).metadata()["description"], "label");
        assert!(schema.field(1).metadata().is_empty());
        let batch = reader.build().unwrap().next().unwrap().unwrap();
        let got = batch.column(0).as_any().downcast_ref::<Float64Array>().unwrap();
        assert_eq!(got.values().to_vec(), x);
        let got = batch.column(1).as_any().downcast_ref::<Int64Array>().unwrap();
        assert_eq!(got.values().to_vec(), vec![1, 0, -7]);
        let got = batch.column(2).as_any().downcast_ref::<StringArray>().unwrap();
        assert_eq!(got.iter().map(|v| v.unwrap().to_string()).collect::<Vec<_>>(), s);
    }

    #[test]
    fn columns_of_different_lengths_are_refused() {
        let (a, b) = (vec![1.0, 2.0], vec![1.0]);
        let fields = [
            Field { name: "a", values: Values::Real(&a), unit: None, description: None },
            Field { name: "b", values: Values::Real(&b), unit: None, description: None },
        ];
        assert!(csv(&fields).unwrap_err().contains("'b' has 1 values where 'a' has 2"));
        assert!(parquet(&fields, &[]).is_err());
    }
}
