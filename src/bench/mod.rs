//! Benchmarks that measure run time against accuracy, as library code so the
//! command line (`rootray bench ...`), `benches/` and the tests share them:
//! [`roots`] times every root finder against the third-party baselines on
//! [`suites`], polynomials with honestly known roots.

pub mod roots;
pub mod suites;
