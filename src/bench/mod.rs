//! Benchmarks that measure run time against accuracy, as library code so the
//! command line (`rootray bench ...`), `benches/` and the tests share them:
//! [`roots`] times every root finder against the third-party baselines on
//! [`suites`], polynomials with honestly known roots (among them the
//! [`extremes`] of magnitude, degree and conditioning); [`accuracy`] renders
//! scenes under a matrix of settings against a reference render. Both mark
//! their [`pareto`] front and write [`table`]s. [`bvh`] times the
//! acceleration structures under every build setting, beside the raw
//! libraries.

pub mod accuracy;
pub mod bvh;
pub mod extremes;
pub mod pareto;
pub mod roots;
pub mod suites;
pub mod table;
