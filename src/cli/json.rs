//! `--json`: the machine-readable summaries the subcommands print on stdout
//! instead of (or, for `render`, beside) their text. One JSON document per
//! run; `render --frames` and `roots` print one object per line (JSON Lines).

use serde_json::{json, Value};

use rootray::bench::table::Table;

/// A number, or for JSON's missing infinities and NaN the strings "inf",
/// "-inf" and "nan".
pub fn number(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else if x.is_nan() {
        json!("nan")
    } else if x > 0.0 {
        json!("inf")
    } else {
        json!("-inf")
    }
}

/// A table as an array of objects, one per row, keyed by the header; a cell
/// that reads as a number is a number.
pub fn table(t: &Table) -> Value {
    Value::Array(
        t.rows
            .iter()
            .map(|row| {
                Value::Object(
                    t.header
                        .iter()
                        .zip(row)
                        .map(|(h, cell)| (h.clone(), cell_value(cell)))
                        .collect(),
                )
            })
            .collect(),
    )
}

fn cell_value(cell: &str) -> Value {
    match cell.trim().parse::<f64>() {
        Ok(x) if x.is_finite() => json!(x),
        _ => json!(cell),
    }
}

/// Prints `v` on stdout as one line.
pub fn print(v: &Value) {
    println!("{v}");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_become_rows_of_numbers_and_text() {
        let mut t = Table::new(&[("method", false), ("ns", true)]);
        t.push(vec!["sturm".into(), "12.5".into()]);
        t.push(vec!["auto".into(), "–".into()]);
        assert_eq!(
            table(&t),
            json!([{"method": "sturm", "ns": 12.5}, {"method": "auto", "ns": "–"}])
        );
        assert_eq!(number(f64::INFINITY), json!("inf"));
    }
}
