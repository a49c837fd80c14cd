//! The polynomial engine on its own: real roots of polynomials given on the
//! command line, by every root finder, with the residual at each root.
//!
//! ```text
//! cargo run --release --example solve_polynomials                      # a few classics
//! cargo run --release --example solve_polynomials -- "-6 11 -6 1" "1 0 -2 0 1"
//! ```
//!
//! Each argument is one polynomial, its coefficients constant term first.
//! Roots are searched in [-1e3, 1e3]; `First` mode (what a ray needs: the
//! nearest hit) is shown beside `All`.

use rootray::poly::{Poly, SolveMode, Solver};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let given: Vec<String> = std::env::args().skip(1).collect();
    run(given).map(|_| ())
}

/// Solves each polynomial (the classics when none is given) and returns
/// the roots `Auto` found in each.
fn run(given: Vec<String>) -> Result<Vec<Vec<f64>>, Box<dyn std::error::Error>> {
    let mut found = Vec::new();
    let inputs: Vec<String> = if given.is_empty() {
        vec![
            "-6 11 -6 1".into(),        // (t-1)(t-2)(t-3)
            "1 0 -2 0 1".into(),        // (t^2-1)^2: two double roots
            "-2 0 1".into(),            // t^2 - 2
            "0.5 -3 1 4 -1 0.2".into(), // a quintic
        ]
    } else {
        given
    };
    for text in &inputs {
        let coeffs = text
            .split_whitespace()
            .map(str::parse::<f64>)
            .collect::<Result<Vec<f64>, _>>()
            .map_err(|e| format!("`{text}`: {e}"))?;
        let p = Poly::try_new(&coeffs).ok_or_else(|| format!("`{text}`: too many coefficients"))?;
        println!("p(t) = {text} (constant first), degree {}", p.degree());
        for solver in Solver::ALL {
            let all = solver.solve(&p, -1e3, 1e3, SolveMode::All);
            let first = solver.solve(&p, -1e3, 1e3, SolveMode::First);
            let residual = all.iter().map(|&t| p.eval(t).abs()).fold(0.0, f64::max);
            println!(
                "  {:<9} roots {:?}  first {:?}  max |p(root)| {residual:.1e}",
                solver.name(),
                &all[..],
                first.first()
            );
            if solver == Solver::Auto {
                found.push(all.to_vec());
            }
        }
    }
    Ok(found)
}

#[cfg(test)]
mod tests {
    #[test]
    fn solves_given_polynomials_and_refuses_bad_numbers() {
        let roots = super::run(vec!["-6 11 -6 1".into(), "1 0 1".into()]).unwrap();
        assert_eq!(roots[0].len(), 3);
        assert!((roots[0][2] - 3.0).abs() < 1e-12);
        assert!(roots[1].is_empty());
        assert!(super::run(vec!["1 x".into()]).is_err());
        assert_eq!(super::run(vec![]).unwrap().len(), 4);
    }
}
