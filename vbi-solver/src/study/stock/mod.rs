//! A bridge stock: a CSV file of bridges, one per row, that a study crosses with its other axes
//! (`vbi sweep --bridges FILE.csv`, or the study field `bridges`).
//!
//! The file ([`STOCK_HEADER`], units in the names):
//!
//! ```text
//! id,spans,span_length_m,mass_per_length_kg_m,flexural_rigidity_nm2,damping_ratio,continuity
//! B-101,1,28,19929,6.6e10,0.02,simple
//! B-102,3,20;32;20,15000,4.0e10;5.5e10;4.0e10,0.03,continuous
//! ```
//!
//! Each of the four span columns holds one value (every span) or `spans` values separated by
//! `;` in driving order. `continuity` is `simple` (discontinuous simple spans) or `continuous`
//! (one girder over every support). Blank lines and lines starting with `#` are skipped. Every
//! error names the file, the line and the column; each bridge's values are checked against the
//! bounds of a scenario (docs/cli.md `## Limits`) as the file is read.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::crossing::scenario::{BridgeModel, MAX_SPANS, Scenario, ScenarioError};

pub mod generate;

/// The header of a stock file.
pub const STOCK_HEADER: &str =
    "id,spans,span_length_m,mass_per_length_kg_m,flexural_rigidity_nm2,damping_ratio,continuity";

/// Most bridges one stock file holds (a national stock is tens of thousands).
pub const MAX_BRIDGES: usize = 100_000;

/// Size limit of a stock file.
pub const MAX_STOCK_BYTES: u64 = 64 << 20;

/// One bridge of a stock.
#[derive(Clone, Debug, PartialEq)]
pub struct StockBridge {
    /// The bridge's id, as the file gives it (unique in the file).
    pub id: String,
    /// Span lengths, m, in driving order.
    pub span_lengths_m: Vec<f64>,
    /// Per span `(mass_per_length_kg_m, flexural_rigidity_nm2, damping_ratio)`.
    pub span_properties: Vec<(f64, f64, f64)>,
    /// Simple spans or a continuous girder.
    pub bridge: BridgeModel,
}

impl StockBridge {
    /// `base` with this bridge's spans, properties and model.
    pub fn apply(&self, base: &Scenario) -> Scenario {
        let mut s = base.clone();
        s.spans = self.span_lengths_m.len();
        s.span_lengths_m = Some(self.span_lengths_m.clone());
        s.span_properties = Some(self.span_properties.clone());
        s.bridge = self.bridge.clone();
        s
    }
}

/// Why a stock file is unusable.
#[derive(Debug, thiserror::Error)]
pub enum StockError {
    /// The file cannot be read.
    #[error(transparent)]
    File(#[from] Box<crate::files::FileError>),
    /// A bridge that a stock file cannot hold (a modal file is not a row of numbers).
    #[error("bridge `{id}`: a stock file holds simple spans or a continuous girder, not {model}")]
    NotInStock {
        /// The bridge's id.
        id: String,
        /// Its model.
        model: String,
    },
    /// A bad header, row or value.
    #[error("bridge stock `{}` line {line}{}: {reason}", .path.display(),
        .column.map_or(String::new(), |c| format!(", column `{c}`")))]
    Line {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// The column, when one is to blame.
        column: Option<&'static str>,
        /// What is wrong.
        reason: String,
    },
}

/// The text of a stock file holding `bridges`, which [`parse_stock`] reads back bit for bit
/// (every number in its shortest round-trip form; a column whose spans agree holds one value).
/// `comment` lines, if any, go first as `# ` lines.
pub fn stock_csv(comment: &str, bridges: &[StockBridge]) -> Result<String, StockError> {
    let mut out = String::new();
    for line in comment.lines() {
        let _ = writeln!(out, "# {line}");
    }
    out.push_str(STOCK_HEADER);
    out.push('\n');
    // One value when every span agrees, else one per span.
    fn column(values: impl Iterator<Item = f64>, show: fn(f64) -> String) -> String {
        let v: Vec<f64> = values.collect();
        if v.iter().all(|x| x.to_bits() == v[0].to_bits()) {
            show(v[0])
        } else {
            v.iter().map(|&x| show(x)).collect::<Vec<_>>().join(";")
        }
    }
    let plain: fn(f64) -> String = |x| format!("{x}");
    let exp: fn(f64) -> String = |x| format!("{x:e}");
    for b in bridges {
        let continuity = match &b.bridge {
            BridgeModel::Simple => "simple",
            BridgeModel::Continuous => "continuous",
            m => {
                return Err(StockError::NotInStock {
                    id: b.id.clone(),
                    model: format!("{m:?}"),
                });
            }
        };
        let p = &b.span_properties;
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{continuity}",
            b.id,
            b.span_lengths_m.len(),
            column(b.span_lengths_m.iter().copied(), plain),
            column(p.iter().map(|q| q.0), plain),
            column(p.iter().map(|q| q.1), exp),
            column(p.iter().map(|q| q.2), plain),
        );
    }
    Ok(out)
}

/// Read a stock file (a bounded read through [`crate::files::read_text`]).
pub fn read_stock(path: &Path) -> Result<Vec<StockBridge>, StockError> {
    let text = crate::files::read_text(path, "bridge stock", MAX_STOCK_BYTES).map_err(Box::new)?;
    parse_stock(&text, path)
}

/// Parse stock text; `path` names the file in errors.
pub fn parse_stock(text: &str, path: &Path) -> Result<Vec<StockBridge>, StockError> {
    let columns: Vec<&'static str> = STOCK_HEADER.split(',').collect();
    let err = |line: usize, column: Option<&'static str>, reason: String| StockError::Line {
        path: path.to_path_buf(),
        line,
        column,
        reason,
    };
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(n, l)| (n + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    match lines.next() {
        Some((_, h)) if h == STOCK_HEADER => {}
        Some((n, h)) => {
            return Err(err(
                n,
                None,
                format!("the header is `{h}`; a stock file's header is exactly `{STOCK_HEADER}`"),
            ));
        }
        None => {
            return Err(err(
                1,
                None,
                "the file is empty: no header, no bridge".into(),
            ));
        }
    }
    let mut out: Vec<StockBridge> = Vec::new();
    let mut seen = std::collections::HashMap::new();
    for (n, l) in lines {
        let f: Vec<&str> = l.split(',').map(str::trim).collect();
        if f.len() != columns.len() {
            return Err(err(
                n,
                None,
                format!("{} fields, not {}", f.len(), columns.len()),
            ));
        }
        if out.len() == MAX_BRIDGES {
            return Err(err(n, None, format!("more than {MAX_BRIDGES} bridges")));
        }
        let id = f[0];
        if id.is_empty()
            || !id
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_./".contains(c))
        {
            return Err(err(
                n,
                Some("id"),
                format!("`{id}`: give letters, digits and - _ . / only"),
            ));
        }
        if let Some(first) = seen.insert(id.to_string(), n) {
            return Err(err(
                n,
                Some("id"),
                format!("`{id}` is already the id of line {first}"),
            ));
        }
        let spans: usize = f[1].parse().ok().filter(|&k| k >= 1).ok_or_else(|| {
            err(
                n,
                Some("spans"),
                format!("`{}` is not a number of spans (at least 1)", f[1]),
            )
        })?;
        // Bounded before one value is spread over the spans: 3e9 spans would allocate 24 GB.
        if spans > MAX_SPANS {
            return Err(err(
                n,
                Some("spans"),
                format!("{spans} spans is more than {MAX_SPANS}"),
            ));
        }
        // One value for every span, or one per span.
        let per_span = |c: usize| -> Result<Vec<f64>, StockError> {
            let words: Vec<&str> = f[c].split(';').map(str::trim).collect();
            if words.len() != 1 && words.len() != spans {
                return Err(err(
                    n,
                    Some(columns[c]),
                    format!(
                        "{} values for {spans} spans: give one (every span) or {spans}",
                        words.len()
                    ),
                ));
            }
            let v = words
                .iter()
                .map(|w| {
                    w.parse::<f64>()
                        .ok()
                        .filter(|x| x.is_finite())
                        .ok_or_else(|| err(n, Some(columns[c]), format!("`{w}` is not a number")))
                })
                .collect::<Result<Vec<f64>, _>>()?;
            Ok(if v.len() == 1 { vec![v[0]; spans] } else { v })
        };
        let (lengths, mass, rigidity, damping) =
            (per_span(2)?, per_span(3)?, per_span(4)?, per_span(5)?);
        let bridge = match f[6].to_ascii_lowercase().as_str() {
            "simple" => BridgeModel::Simple,
            "continuous" => BridgeModel::Continuous,
            w => {
                return Err(err(
                    n,
                    Some("continuity"),
                    format!("`{w}`: give `simple` or `continuous`"),
                ));
            }
        };
        let b = StockBridge {
            id: id.to_string(),
            span_lengths_m: lengths,
            span_properties: (0..spans)
                .map(|k| (mass[k], rigidity[k], damping[k]))
                .collect(),
            bridge,
        };
        // The bounds of a scenario, named by the stock's column.
        b.apply(&Scenario::default()).validate().map_err(|e| {
            let column = match &e {
                ScenarioError::Field { field, .. } if field.contains("span_length") => {
                    Some("span_length_m")
                }
                _ => None,
            };
            err(n, column, crate::study::sweep::chain(&e))
        })?;
        out.push(b);
    }
    if out.is_empty() {
        return Err(err(1, None, "no bridge: the file has a header only".into()));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Vec<StockBridge>, String> {
        parse_stock(text, Path::new("stock.csv")).map_err(|e| e.to_string())
    }

    /// One value stands for every span; a list gives each span its own.
    #[test]
    fn rows_give_every_span_its_values() {
        let b = parse(&format!(
            "# two bridges\n{STOCK_HEADER}\nA,1,28,19929,6.6e10,0.02,simple\n\n\
             B,3,20;32;20,15000,4e10;5.5e10;4e10,0.03,Continuous\n"
        ))
        .unwrap();
        assert_eq!(b.len(), 2);
        assert_eq!(b[0].span_lengths_m, vec![28.0]);
        assert_eq!(b[0].span_properties, vec![(19929.0, 6.6e10, 0.02)]);
        assert_eq!(b[1].span_lengths_m, vec![20.0, 32.0, 20.0]);
        assert_eq!(b[1].span_properties[1], (15000.0, 5.5e10, 0.03));
        assert_eq!(b[1].bridge, BridgeModel::Continuous);
    }

    /// Bad files are refused with their line and column.
    #[test]
    fn bad_files_name_line_and_column() {
        let h = STOCK_HEADER;
        let cases = [
            ("id,spans\nA,1\n", "line 1: the header is"),
            (&format!("{h}\n") as &str, "no bridge"),
            (
                &format!("{h}\nA,1,28,19929,6.6e10,0.02\n"),
                "line 2: 6 fields, not 7",
            ),
            (
                &format!("{h}\nA,1,28,19929,6.6e10,0.02,simple\nA,1,30,19929,6.6e10,0.02,simple\n"),
                "line 3, column `id`: `A` is already the id of line 2",
            ),
            (
                &format!("{h}\n\nA,2,28;x,19929,6.6e10,0.02,simple\n"),
                "line 3, column `span_length_m`: `x` is not a number",
            ),
            (
                &format!("{h}\nA,3,28;30,19929,6.6e10,0.02,simple\n"),
                "line 2, column `span_length_m`: 2 values for 3 spans",
            ),
            (
                &format!("{h}\nA,0,28,19929,6.6e10,0.02,simple\n"),
                "line 2, column `spans`",
            ),
            // Named by its own column, and refused before 24 GB of span values are spread.
            (
                &format!("{h}\nA,3000000000,28,19929,6.6e10,0.02,simple\n"),
                "line 2, column `spans`: 3000000000 spans is more than 1000",
            ),
            (
                &format!("{h}\nA,1,28,19929,6.6e10,0.02,hinged\n"),
                "line 2, column `continuity`: `hinged`",
            ),
            (
                &format!("{h}\nA,1,28,19929,6.6e10,1.5,simple\n"),
                "line 2: ",
            ),
            (
                &format!("{h}\nA B,1,28,19929,6.6e10,0.02,simple\n"),
                "column `id`",
            ),
        ];
        for (text, want) in cases {
            let e = parse(text).unwrap_err();
            assert!(e.starts_with("bridge stock `stock.csv` "), "{e}");
            assert!(e.contains(want), "{text}: {e}");
        }
        // The bound of a damping ratio is the scenario's, reported on the stock's line.
        let e = parse(&format!("{h}\nA,1,28,19929,6.6e10,1.5,simple\n")).unwrap_err();
        assert!(e.contains("damping ratio 1.5"), "{e}");
    }
}
