//! Criterion benchmarks: every method (ours and, with the default
//! `baselines` feature, kurbo / polycool / roots) on representative suites,
//! in both modes. The full time/error sweep over all suites and degrees is
//! `rootray::bench::roots::run_roots_bench` (`rootray bench roots`).

use criterion::{criterion_group, criterion_main, Criterion};
use rootray::bench::roots::Method;
use rootray::bench::suites::{generate, SuiteKind};
use rootray::poly::{Roots, SolveMode};
use std::hint::black_box;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let suites = [
        (SuiteKind::TorusRandom { shifted: true }, 4),
        (SuiteKind::TorusGrazing { shifted: true }, 4),
        (SuiteKind::Random, 4),
        (SuiteKind::Random, 8),
        (SuiteKind::Random, 16),
    ];
    for (kind, d) in suites {
        let cases = generate(kind, d, 200, 42);
        let mut g = c.benchmark_group(format!("{}-d{d}", kind.name()));
        g.sample_size(20)
            .warm_up_time(Duration::from_millis(300))
            .measurement_time(Duration::from_secs(1));
        for m in Method::all().into_iter().filter(|m| m.supports(d)) {
            for mode in [SolveMode::All, SolveMode::First] {
                g.bench_function(format!("{}-{mode:?}", m.name()), |b| {
                    let mut buf = Roots::new();
                    b.iter(|| {
                        let mut n = 0;
                        for cs in &cases {
                            n += m.solve(black_box(cs), mode, &mut buf);
                        }
                        n
                    })
                });
            }
        }
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
