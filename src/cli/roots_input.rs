//! `rootray roots`: solve polynomials read from text, one per line.

use rootray::poly::{Poly, SolveMode, Solver, MAX_DEGREE};
use std::io::{BufRead, Write};

#[derive(Debug, thiserror::Error)]
pub enum RootsInputError {
    #[error("line {line}: `{token}` is not a number")]
    BadNumber { line: usize, token: String },
    #[error("line {line}: {count} coefficients, at most {max} allowed (degree {MAX_DEGREE})", max = MAX_DEGREE + 1)]
    TooManyCoefficients { line: usize, count: usize },
    #[error("I/O error: {0}")]
    Io(#[from] std::io::Error),
}

/// Reads one polynomial per line (coefficients, constant term first,
/// whitespace-separated; blank lines and `#` comments skipped) and writes
/// the roots in `interval` of each as one space-separated line (empty if
/// none), or with `json` one JSON object per polynomial: its line number,
/// coefficients and roots. Stops at the first malformed line with its
/// 1-based number.
pub fn run_roots_cli(
    input: impl BufRead,
    mut out: impl Write,
    solver: Solver,
    interval: (f64, f64),
    mode: SolveMode,
    json: bool,
) -> Result<(), RootsInputError> {
    let mut coeffs = Vec::with_capacity(MAX_DEGREE + 1);
    for (i, line) in input.lines().enumerate() {
        let line = line?;
        let text = line.split('#').next().unwrap_or("").trim();
        if text.is_empty() {
            continue;
        }
        coeffs.clear();
        for token in text.split_whitespace() {
            let v = token
                .parse::<f64>()
                .map_err(|_| RootsInputError::BadNumber {
                    line: i + 1,
                    token: token.to_string(),
                })?;
            coeffs.push(v);
        }
        let p = Poly::try_new(&coeffs).ok_or(RootsInputError::TooManyCoefficients {
            line: i + 1,
            count: coeffs.len(),
        })?;
        let (t0, t1) = finite_interval(&p, interval);
        let roots = solver.solve(&p, t0, t1, mode);
        if json {
            let v = serde_json::json!({
                "line": i + 1,
                "coefficients": coeffs,
                "solver": solver.name(),
                "roots": roots.iter().copied().collect::<Vec<f64>>(),
            });
            writeln!(out, "{v}")?;
            continue;
        }
        let strs: Vec<String> = roots.iter().map(|r| r.to_string()).collect();
        writeln!(out, "{}", strs.join(" "))?;
    }
    Ok(())
}

/// The solvers take finite intervals; an infinite end is replaced by the
/// Cauchy bound 1 + max |a_i / a_n|, outside which no root lies.
fn finite_interval(p: &Poly, (t0, t1): (f64, f64)) -> (f64, f64) {
    if t0.is_finite() && t1.is_finite() {
        return (t0, t1);
    }
    let c = p.coeffs();
    let lead = c.iter().rposition(|&a| a != 0.0).map_or(0.0, |i| c[i]);
    let bound = 1.0
        + c[..c.len().saturating_sub(1)]
            .iter()
            .map(|a| (a / lead).abs())
            .fold(0.0, f64::max);
    let bound = if bound.is_finite() { bound } else { f64::MAX };
    (t0.max(-bound), t1.min(bound))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(input: &str) -> Result<String, RootsInputError> {
        let mut out = Vec::new();
        run_roots_cli(
            input.as_bytes(),
            &mut out,
            Solver::Auto,
            (-10.0, 10.0),
            SolveMode::All,
            false,
        )?;
        Ok(String::from_utf8(out).unwrap())
    }

    #[test]
    fn parses_and_solves() {
        let s = run("# x^2 - 1\n-1 0 1\n\n  2 1  # linear\n1 0 1\n").unwrap();
        assert_eq!(s, "-1 1\n-2\n\n");
    }

    #[test]
    fn reports_line_numbers() {
        let e = run("1 1\n\n1 x 2\n").unwrap_err();
        assert!(matches!(e, RootsInputError::BadNumber { line: 3, .. }));
        assert_eq!(e.to_string(), "line 3: `x` is not a number");
        let e = run(&"1 ".repeat(18)).unwrap_err();
        assert!(matches!(
            e,
            RootsInputError::TooManyCoefficients { line: 1, count: 18 }
        ));
    }

    #[test]
    fn infinite_interval_finds_every_real_root() {
        let mut out = Vec::new();
        run_roots_cli(
            "-300 10 1\n".as_bytes(),
            &mut out,
            Solver::Auto,
            (f64::NEG_INFINITY, f64::INFINITY),
            SolveMode::All,
            false,
        )
        .unwrap();
        let roots: Vec<f64> = String::from_utf8(out)
            .unwrap()
            .split_whitespace()
            .map(|r| r.parse().unwrap())
            .collect();
        // x² + 10x - 300 = (x + 5)² - 325.
        let r = 325f64.sqrt();
        assert_eq!(roots.len(), 2, "{roots:?}");
        assert!((roots[0] - (-5.0 - r)).abs() < 1e-12 && (roots[1] - (-5.0 + r)).abs() < 1e-12);
    }
}
