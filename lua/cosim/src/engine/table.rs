//! CSV tables of time series, as cosim and fmpy write them and as the FMI cross-check
//! files give inputs: a header of names (quoted or not), `time` first, one row per
//! sample; `true` and `false` cells are 1 and 0.

use fmi_import::{Error, Result};
use std::path::Path;

pub struct Table {
    /// The column names, time's first.
    pub names: Vec<String>,
    /// The cells as text, each read as a number when its column is asked for, with
    /// the line it stands on.
    rows: Vec<(usize, Vec<String>)>,
    path: String,
}

/// A cell without its surrounding blanks and quotes.
fn cell(text: &str) -> &str {
    let text = text.trim();
    text.strip_prefix('"').and_then(|t| t.strip_suffix('"')).unwrap_or(text)
}

impl Table {
    pub fn read(path: &Path) -> Result<Table> {
        let shown = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| Error::new(format!("{shown}: {e}")))?;
        let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
        let (_, header) = lines.next().ok_or_else(|| Error::new(format!("{shown}: empty file")))?;
        let names = header.split(',').map(|c| cell(c).to_string()).collect();
        let rows = lines.map(|(n, line)| (n + 1, line.split(',').map(|c| cell(c).to_string()).collect())).collect();
        Ok(Table { names, rows, path: shown })
    }

    fn number(&self, line: usize, cells: &[String], k: usize) -> Result<f64> {
        let text = cells.get(k).map(String::as_str).unwrap_or("");
        match text {
            "true" => Ok(1.0),
            "false" => Ok(0.0),
            _ => text
                .parse::<f64>()
                .map_err(|_| Error::new(format!("{}:{line}: column {} ('{text}') is not a number", self.path, k + 1))),
        }
    }

    /// The time column and the column `name`.
    pub fn column(&self, name: &str) -> Result<(Vec<f64>, Vec<f64>)> {
        let k = self.names.iter().position(|n| n == name).ok_or_else(|| {
            Error::new(format!("{}: no column '{name}' (columns: {})", self.path, self.names.join(", ")))
        })?;
        self.rows
            .iter()
            .map(|(line, cells)| Ok((self.number(*line, cells, 0)?, self.number(*line, cells, k)?)))
            .collect()
    }
}
