//! A table of text cells written as markdown or CSV, and the number
//! formats the benchmark tables share.

/// A header and rows of cells; `right` marks the columns aligned right in
/// markdown (the numbers).
#[derive(Clone, Debug, Default)]
pub struct Table {
    pub header: Vec<String>,
    pub right: Vec<bool>,
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// Columns named by `(title, right-aligned)`.
    pub fn new(columns: &[(&str, bool)]) -> Self {
        Self {
            header: columns.iter().map(|c| c.0.to_string()).collect(),
            right: columns.iter().map(|c| c.1).collect(),
            rows: Vec::new(),
        }
    }

    pub fn push(&mut self, row: Vec<String>) {
        self.rows.push(row);
    }

    pub fn markdown(&self) -> String {
        let line = |cells: &[String]| format!("| {} |\n", cells.join(" | "));
        let rule: Vec<String> = self
            .right
            .iter()
            .map(|&r| if r { "---:" } else { "---" }.to_string())
            .collect();
        let mut s = line(&self.header) + &line(&rule);
        for r in &self.rows {
            s += &line(r);
        }
        s
    }

    /// RFC 4180: a cell with a comma, quote or line break is quoted.
    pub fn csv(&self) -> String {
        let cell = |c: &String| {
            if c.contains([',', '"', '\n', '\r']) {
                format!("\"{}\"", c.replace('"', "\"\""))
            } else {
                c.clone()
            }
        };
        let line = |cells: &[String]| cells.iter().map(cell).collect::<Vec<_>>().join(",") + "\n";
        let mut s = line(&self.header);
        for r in &self.rows {
            s += &line(r);
        }
        s
    }
}

/// Two significant digits in exponent form; `0` for zero, `–` for NaN.
pub fn fmt_e(x: f64) -> String {
    if x.is_nan() {
        "–".into()
    } else if x == 0.0 {
        "0".into()
    } else {
        format!("{x:.1e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markdown_and_csv_hold_the_cells() {
        let mut t = Table::new(&[("name", false), ("n", true)]);
        t.push(vec!["a, \"b\"".into(), "1".into()]);
        assert_eq!(
            t.markdown(),
            "| name | n |\n| --- | ---: |\n| a, \"b\" | 1 |\n"
        );
        assert_eq!(t.csv(), "name,n\n\"a, \"\"b\"\"\",1\n");
        assert_eq!(fmt_e(0.0), "0");
        assert_eq!(fmt_e(12345.0), "1.2e4");
    }
}
