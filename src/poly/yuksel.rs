//! Derivative-interval bracketing (C. Yuksel, "High-Performance Polynomial
//! Root Finding for Graphics", HPG 2022).
//!
//! The roots of `p'` split `[t0, t1]` into pieces on which `p` is monotonic,
//! so each piece holds at most one root, and exactly one iff `p` changes
//! sign across it. The roots of `p'` come recursively from `p''`, down to a
//! quadratic derivative, solved in closed form. Derivatives are taken as
//! `p^(k)/k!` (binomial coefficients, exact, from a table) and formed level
//! by level, with nothing allocated.
//!
//! Inside a bracket the iteration is safeguarded by bisection (a step
//! leaving the bracket, or not at least halving the previous step, is
//! replaced by the midpoint — the geometric mean on a bracket of one sign
//! spanning more than a factor 8), so convergence is guaranteed. The step
//! is Laguerre's (cubically convergent, and exact for `(x - r)^n`, so it
//! does not creep where `p` behaves like a power of `x`, as between roots of
//! very different magnitudes), from a start on a model of `q` that is flat
//! at the critical bracket ends ([`Lane::start`]).
//!
//! Speed: one iteration is one Horner pass, a
//! chain of dependent multiply-adds whose latency sets its time, and the
//! brackets of one level are independent; so they iterate four at a time
//! in lockstep, their Horner passes in one AVX register
//! ([`newton_lanes`]), and the solver runs compiled with FMA when the CPU
//! has it (runtime-detected; the fused operations round once, so the error
//! bounds written for unfused ones still hold). Against Newton from a
//! regula-falsi start, the Laguerre step from this start takes about half
//! the iterations per bracket at degree 16 (`docs/benchmarks.md`).
//!
//! Precision: critical points stop once plain Horner's value is within its
//! own error bound, or when the step sequence predicts an error below an
//! ulp after the current step. For the returned roots the iteration
//! continues on the compensated value from there (in a tight cluster the
//! plain noise region is wide, and stopping in it costs digits), or, when
//! the plain iteration converged first, one compensated Newton step
//! supplies the last digits. The signs at the returned polynomial's
//! critical points come from plain (unfused) Horner, like
//! [`Poly::touches_zero`].
//!
//! Tangent roots: an interior critical point whose two neighbouring
//! brackets both show no sign change is a local extremum; it is reported if
//! [`Poly::touches_zero`] holds there. In `First` mode the scan stops at the
//! first bracket (or tangent point) that yields a root.

use super::compensated::compensated_body;
use super::dispatch::cpu_dispatch;
use super::polynomial::touches_zero_plain;
use super::touch::{resolve_extremum, Extremum};
use super::{analytic, Poly, Roots, SolveMode, MAX_DEGREE};
use crate::math::cost;
use crate::math::float::gamma;
use crate::math::float::UNIT_ROUNDOFF;

/// Brackets whose iterations run in lockstep (see [`newton_lanes`]).
const LANES: usize = 4;
/// Relative error, extrapolated from the last two steps, below which the
/// iteration stops without another evaluation ([`newton_step`]): a quarter
/// ulp for critical points; 1e-12 for the returned roots, whose last
/// digits then come from the compensated Newton step (which squares it).
const CRIT_TOL: f64 = 0.25 * UNIT_ROUNDOFF;
const TOP_TOL: f64 = 1e-12;

cpu_dispatch! {
    /// The four-lane evaluations use AVX intrinsics besides FMA.
    pub fn solve_into(p: &Poly, t0: f64, t1: f64, mode: SolveMode, out: &mut Roots) = solve_body["fma", "avx"];
}

/// `a * b + c`, fused when compiled with FMA (one rounding instead of two:
/// the Horner error bounds, written for unfused operations, still hold).
#[inline(always)]
fn fmadd<const FMA: bool>(a: f64, b: f64, c: f64) -> f64 {
    if FMA {
        a.mul_add(b, c)
    } else {
        a * b + c
    }
}

#[inline(always)]
fn solve_body<const FMA: bool>(p: &Poly, t0: f64, t1: f64, mode: SolveMode, out: &mut Roots) {
    let n = p.degree();
    // Level n-1 (a scaled derivative) is linear; level n-2 is quadratic and
    // solved in closed form (one Newton level saved). Their roots are the
    // critical points of the next level up. Each level's polynomial is formed
    // on the fly from `p` (no derivative chain kept in memory).
    let mut crit = Roots::new();
    if n == 1 {
        let x = -p.coeffs()[0] / p.coeffs()[1];
        if x >= t0 && x <= t1 {
            out.push(x);
        }
        return;
    }
    if n == 2 {
        let lin = p.scaled_derivative(1);
        let x = -lin.coeffs()[0] / lin.coeffs()[1];
        if x > t0 && x < t1 {
            crit.push(x);
        }
    } else {
        let q = p.scaled_derivative(n - 2);
        let c = q.coeffs();
        let mut r = analytic::Found::default();
        analytic::quadratic(c[2], c[1], c[0], 1.0, &mut r);
        let (mut x0, mut x1) = (r.roots.first().copied(), r.roots.get(1).copied());
        if let (Some(a), Some(b)) = (x0, x1) {
            if b < a {
                (x0, x1) = (Some(b), Some(a));
            }
        }
        for x in [x0, x1].into_iter().flatten() {
            if x > t0 && x < t1 {
                crit.push(x);
            }
        }
        // The levels' roots ping-pong between two buffers (swapping the
        // references, not 136-byte `Roots`).
        let mut ncur = crit.len();
        let (mut bufa, mut bufb) = ([0.0; MAX_DEGREE + 2], [0.0; MAX_DEGREE + 2]);
        bufa[..ncur].copy_from_slice(&crit);
        let (mut cur, mut nxt) = (&mut bufa, &mut bufb);
        for k in (1..n - 2).rev() {
            let q = p.scaled_derivative(k);
            let m = bracket_roots::<FMA>(&q, &cur[..ncur], t0, t1, SolveMode::All, false, nxt);
            ncur = m.min(q.degree());
            std::mem::swap(&mut cur, &mut nxt);
        }
        let mut res = [0.0; MAX_DEGREE + 2];
        let m = bracket_roots::<FMA>(p, &cur[..ncur], t0, t1, mode, true, &mut res);
        for &r in &res[..m] {
            out.push(r);
        }
        return;
    }
    let mut res = [0.0; MAX_DEGREE + 2];
    let m = bracket_roots::<FMA>(p, &crit, t0, t1, mode, true, &mut res);
    for &r in &res[..m] {
        out.push(r);
    }
}

/// A bracket `[a, b]` with a sign change, and where its root goes.
#[derive(Clone, Copy, Default)]
struct Task {
    a: f64,
    b: f64,
    fa: f64,
    fb: f64,
    slot: usize,
    /// Whether `a` (`b`) is a root of `q'` (not an interval end).
    a_crit: bool,
    b_crit: bool,
}

impl Task {
    /// The bracket `[a, b]` between scan points `i - 1` and `i` of `k`
    /// critical points (point 0 is `t0`, point `k + 1` is `t1`).
    #[inline(always)]
    fn bracket(a: f64, b: f64, fa: f64, fb: f64, slot: usize, i: usize, k: usize) -> Task {
        Task {
            a,
            b,
            fa,
            fb,
            slot,
            a_crit: i > 1,
            b_crit: i <= k,
        }
    }
}

/// Roots of `q` in `[t0, t1]` given the sorted roots `crit` of `q'` inside,
/// into `res`; returns their number.
/// `top` enables the tangent test and the compensated last digits, which
/// only matter for the polynomial whose roots are returned.
///
/// The scan over the brackets only records which ones change sign; their
/// Newton iterations then run interleaved ([`newton_lanes`]).
#[inline(always)]
fn bracket_roots<const FMA: bool>(
    q: &Poly,
    crit: &[f64],
    t0: f64,
    t1: f64,
    mode: SolveMode,
    top: bool,
    res: &mut [f64; MAX_DEGREE + 2],
) -> usize {
    let k = crit.len().min(MAX_DEGREE);
    let mut xs = [0.0; MAX_DEGREE + 2];
    xs[0] = t0;
    xs[1..=k].copy_from_slice(&crit[..k]);
    xs[k + 1] = t1;
    let mut fs = [0.0; MAX_DEGREE + 2];
    // Plain-Horner error bounds at the ends (top level only).
    let mut bs = [0.0; MAX_DEGREE + 2];
    if top {
        // The signs at the returned polynomial's critical points decide
        // between a tangent and a close pair where p is in its rounding
        // noise there: plain Horner, as `Poly::touches_zero` evaluates.
        for ((f, e), &x) in fs.iter_mut().zip(bs.iter_mut()).zip(&xs[..k + 2]) {
            (*f, *e) = q.eval_with_bound(x);
        }
    } else {
        eval_many::<FMA>(q.coeffs(), &xs[..k + 2], &mut fs[..k + 2]);
    }
    let mut nres = 0;
    let mut tasks = [Task::default(); MAX_DEGREE + 1];
    let mut ntasks = 0;
    let first = mode == SolveMode::First;
    if !top {
        // Critical points (All mode, no tangent test): the same scan with
        // the task written unconditionally and kept or not by its count,
        // so the unpredictable "sign changed" test is not a branch.
        let (mut lo, mut flo) = (t0, fs[0]);
        if flo == 0.0 {
            res[0] = t0;
            nres = 1;
        }
        for i in 1..k + 2 {
            let (x, fx) = (xs[i], fs[i]);
            let changed = (flo != 0.0) & (fx != 0.0) & ((flo < 0.0) != (fx < 0.0));
            tasks[ntasks] = Task::bracket(lo, x, flo, fx, nres, i, k);
            ntasks += changed as usize;
            nres += changed as usize;
            if fx == 0.0 && x > lo {
                res[nres] = x;
                nres += 1;
            }
            lo = x;
            flo = fx;
        }
        newton_lanes::<FMA>(q, &tasks[..ntasks], top, res);
        return nres;
    }
    'scan: {
        let mut lo = t0;
        let mut flo = fs[0];
        if flo == 0.0 {
            res[nres] = t0;
            nres += 1;
            if first {
                break 'scan;
            }
        }
        // Interior critical point whose left bracket had no sign change.
        // (`pending` holds its value's distance from zero in bounds.)
        let mut pending: Option<(f64, f64)> = None;
        for i in 1..k + 2 {
            let (x, fx) = (xs[i], fs[i]);
            let changed = flo != 0.0 && fx != 0.0 && (flo < 0.0) != (fx < 0.0);
            if let Some((c, ratio)) = pending.take() {
                // `touches_zero_plain` recomputes this same plain value and
                // bound and accepts within `TANGENT_SLACK` (2) bounds: far
                // beyond that, the extremum is clearly off zero, and the
                // second evaluation is skipped. Past it, the rule of
                // `touch` decides (a touch, a hidden real pair, or nothing).
                if !changed && ratio <= 8.0 && touches_zero_plain(q.coeffs(), c) {
                    let before = nres;
                    match resolve_extremum(q.coeffs(), c) {
                        Extremum::Clear => {}
                        Extremum::Touch(t) => {
                            res[nres] = t;
                            nres += 1;
                        }
                        // (At most `n` real roots exist: the guard only
                        // stops numerical garbage from overrunning.)
                        Extremum::Pair(a, b) if nres + 2 <= res.len() => {
                            res[nres] = a;
                            res[nres + 1] = b;
                            nres += 2;
                        }
                        Extremum::Pair(..) => {}
                    }
                    if first && nres > before {
                        break 'scan;
                    }
                }
            }
            if changed {
                tasks[ntasks] = Task::bracket(lo, x, flo, fx, nres, i, k);
                ntasks += 1;
                nres += 1;
                if first {
                    break 'scan;
                }
            } else if fx == 0.0 && x > lo {
                res[nres] = x;
                nres += 1;
                if first {
                    break 'scan;
                }
            } else if top && i <= k && fx != 0.0 {
                pending = Some((x, fx.abs() / bs[i]));
            }
            lo = x;
            flo = fx;
        }
    }
    newton_lanes::<FMA>(q, &tasks[..ntasks], top, res);
    nres
}

/// `q` at each of `xs` into `fs`, four independent Horner chains at a time
/// (one chain is latency-bound; interleaved, they overlap).
#[inline(always)]
fn eval_many<const FMA: bool>(c: &[f64], xs: &[f64], fs: &mut [f64]) {
    let n = c.len() - 1;
    for (xc, fc) in xs.chunks(LANES).zip(fs.chunks_mut(LANES)) {
        let mut x = [0.0; LANES];
        x[..xc.len()].copy_from_slice(xc);
        #[cfg(target_arch = "x86_64")]
        {
            if FMA {
                // SAFETY: as in `eval4`.
                let s = unsafe { values4_avx(c, &x) };
                fc.copy_from_slice(&s[..xc.len()]);
                continue;
            }
        }
        let mut s = [c[n]; LANES];
        for &a in c[..n].iter().rev() {
            for l in 0..LANES {
                s[l] = fmadd::<FMA>(s[l], x[l], a);
            }
        }
        fc.copy_from_slice(&s[..xc.len()]);
    }
}

/// `(q, q', Horner error bound of q)` at four points at once (see
/// [`Poly::eval_with_derivative_and_bound`]).
#[inline(always)]
fn eval4<const FMA: bool>(c: &[f64], x: &[f64; LANES]) -> [[f64; LANES]; 4] {
    #[cfg(target_arch = "x86_64")]
    {
        if FMA {
            // SAFETY: `FMA` is only set on the path checked for the CPU
            // feature (`solve_into`).
            return unsafe { eval4_avx(c, x) };
        }
    }
    let n = c.len() - 1;
    let mut s = [c[n]; LANES];
    let mut d = [0.0; LANES];
    let mut e = [0.0; LANES];
    let mut m = [c[n].abs(); LANES];
    let ax = x.map(f64::abs);
    for &a in c[..n].iter().rev() {
        let aa = a.abs();
        for l in 0..LANES {
            e[l] = fmadd::<FMA>(e[l], x[l], d[l]);
            d[l] = fmadd::<FMA>(d[l], x[l], s[l]);
            s[l] = fmadd::<FMA>(s[l], x[l], a);
            m[l] = fmadd::<FMA>(m[l], ax[l], aa);
        }
    }
    let g = gamma(2 * n.max(1));
    [s, d, e, m.map(|v| g * v)]
}

/// [`eval4`] with the four lanes in one AVX register: three fused
/// multiply-adds per coefficient, as fast as evaluating at one point.
/// (The compiler left the lane loop scalar.)
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx,fma")]
#[inline]
unsafe fn eval4_avx(c: &[f64], x: &[f64; LANES]) -> [[f64; LANES]; 4] {
    use std::arch::x86_64::*;
    let n = c.len() - 1;
    let xv = _mm256_loadu_pd(x.as_ptr());
    let abs_mask = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fff_ffff_ffff_ffff));
    let ax = _mm256_and_pd(xv, abs_mask);
    let mut s = _mm256_set1_pd(c[n]);
    let mut d = _mm256_setzero_pd();
    let mut e = _mm256_setzero_pd();
    let mut m = _mm256_set1_pd(c[n].abs());
    for &a in c[..n].iter().rev() {
        e = _mm256_fmadd_pd(e, xv, d);
        d = _mm256_fmadd_pd(d, xv, s);
        s = _mm256_fmadd_pd(s, xv, _mm256_set1_pd(a));
        m = _mm256_fmadd_pd(m, ax, _mm256_set1_pd(a.abs()));
    }
    m = _mm256_mul_pd(m, _mm256_set1_pd(gamma(2 * n.max(1))));
    let mut out = [[0.0; LANES]; 4];
    _mm256_storeu_pd(out[0].as_mut_ptr(), s);
    _mm256_storeu_pd(out[1].as_mut_ptr(), d);
    _mm256_storeu_pd(out[2].as_mut_ptr(), e);
    _mm256_storeu_pd(out[3].as_mut_ptr(), m);
    out
}

/// Plain Horner values at four points in one AVX register.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx,fma")]
#[inline]
unsafe fn values4_avx(c: &[f64], x: &[f64; LANES]) -> [f64; LANES] {
    use std::arch::x86_64::*;
    let n = c.len() - 1;
    let xv = _mm256_loadu_pd(x.as_ptr());
    let mut s = _mm256_set1_pd(c[n]);
    for &a in c[..n].iter().rev() {
        s = _mm256_fmadd_pd(s, xv, _mm256_set1_pd(a));
    }
    let mut out = [0.0; LANES];
    _mm256_storeu_pd(out.as_mut_ptr(), s);
    out
}

/// A bracket of one sign spanning more than a factor 8: there `q` behaves
/// like a power of `x` (roots of very different magnitudes), Newton creeps
/// and arithmetic bisection needs a step per factor of two.
#[inline(always)]
fn wide(a: f64, b: f64) -> bool {
    (a > 0.0 && b > 8.0 * a) || (b < 0.0 && a < 8.0 * b)
}

/// The bisection point of `[a, b]`: the geometric mean on a [`wide`]
/// bracket (halving the ratio's logarithm), else the midpoint.
#[inline(always)]
fn split(a: f64, b: f64) -> f64 {
    if wide(a, b) {
        let g = (a * b).sqrt();
        if a > 0.0 {
            g
        } else {
            -g
        }
    } else {
        0.5 * (a + b)
    }
}

/// Laguerre's step `x - x_new` for a degree-`n` polynomial from its value,
/// derivative and half second derivative: cubically convergent, and exact
/// for `(x - r)^n`, so it does not creep where the polynomial behaves like
/// a power of `x` (roots of very different magnitudes). Falls back to
/// Newton's step if the square root's argument is negative (complex roots
/// nearby).
#[inline(always)]
fn laguerre_step(n: f64, f: f64, df: f64, half_d2: f64) -> f64 {
    // n / (G ± sqrt((n-1)(nH - G^2))) with G = q'/q, H = G^2 - q''/q,
    // multiplied through by q: one square root and one division.
    let disc = (n - 1.0) * ((n - 1.0) * df * df - 2.0 * n * f * half_d2);
    if !(0.0..f64::INFINITY).contains(&disc) {
        return f / df;
    }
    let r = disc.sqrt();
    n * f / if df >= 0.0 { df + r } else { df - r }
}

/// State of one safeguarded Newton iteration (see [`newton_step`]).
#[derive(Clone, Copy, Default)]
struct Lane {
    a: f64,
    b: f64,
    x: f64,
    last_step: f64,
    a_negative: bool,
    compensated: bool,
    iters: u32,
    slot: usize,
}

impl Lane {
    /// The start in the bracket of `t`. `q'` vanishes at a bracket end
    /// that is a critical point, so `q` is modelled on the bracket by the
    /// smoothstep cubic (both ends critical) or the parabola (one end)
    /// with that flatness through the two end values, and the iteration
    /// starts from the model's root; regula falsi (the straight line)
    /// between the interval ends. Measured: 0.4 fewer iterations per
    /// bracket than regula falsi everywhere (degree 16, `random`: 4.0 →
    /// 3.6 with Laguerre's step), and most of the bisection fallbacks gone.
    #[inline(always)]
    fn start(t: &Task) -> Lane {
        let (a, b) = (t.a, t.b);
        // Fraction of the way from `a` where the straight line crosses 0.
        let r = t.fa / (t.fa - t.fb);
        let u = match (t.a_crit, t.b_crit) {
            (true, true) => {
                // 3u^2 - 2u^3 = r: the parabolas at the nearer end
                // (3u^2 = r), widened by 1.2, and one Newton step on the
                // cubic (the model is no better than a few percent: more
                // steps were measured not to pay).
                let mut u = if r < 0.5 {
                    (r / 3.0).sqrt() * 1.2
                } else {
                    1.0 - ((1.0 - r) / 3.0).sqrt() * 1.2
                };
                let s = u * u * (3.0 - 2.0 * u) - r;
                u -= s / (6.0 * u * (1.0 - u));
                u
            }
            (true, false) => r.sqrt(),
            (false, true) => 1.0 - (1.0 - r).sqrt(),
            (false, false) => r,
        };
        let mut x = a + u * (b - a);
        if wide(a, b) {
            x = split(a, b);
        }
        if !(x > a && x < b) {
            x = 0.5 * (a + b);
        }
        Lane {
            a,
            b,
            x,
            last_step: b - a,
            a_negative: t.fa < 0.0,
            compensated: false,
            iters: 0,
            slot: t.slot,
        }
    }
}

/// Solves the bracket tasks, writing each root into `res[slot]`.
///
/// An iteration is one Horner pass, a chain of dependent multiply-adds
/// whose latency, not the arithmetic, sets its time; the brackets of one
/// level are independent. So up to [`LANES`] of them iterate in lockstep,
/// their Horner passes in one loop ([`eval4`], one AVX register with FMA);
/// a lane whose root has converged takes the next bracket.
#[inline(always)]
fn newton_lanes<const FMA: bool>(q: &Poly, tasks: &[Task], precise: bool, res: &mut [f64]) {
    let c = q.coeffs();
    let mut lanes = [Lane::default(); LANES];
    let mut next = 0;
    let mut active = 0;
    while active < LANES && next < tasks.len() {
        lanes[active] = Lane::start(&tasks[next]);
        next += 1;
        active += 1;
    }
    // A lane's step is a unit of the ray's work ([`cost`]), added once.
    let mut steps = 0u64;
    while active > 0 {
        steps += active as u64;
        let mut x = [lanes[0].x; LANES];
        for l in 1..active {
            x[l] = lanes[l].x;
        }
        let [mut f, mut df, mut h, mut bound] = eval4::<FMA>(c, &x);
        let mut l = 0;
        while l < active {
            match newton_step(q, &mut lanes[l], f[l], df[l], h[l], bound[l], precise) {
                None => l += 1,
                Some(r) => {
                    res[lanes[l].slot] = r;
                    if next < tasks.len() {
                        lanes[l] = Lane::start(&tasks[next]);
                        next += 1;
                        l += 1;
                    } else {
                        active -= 1;
                        lanes[l] = lanes[active];
                        f[l] = f[active];
                        df[l] = df[active];
                        h[l] = h[active];
                        bound[l] = bound[active];
                    }
                }
            }
        }
    }
    cost::add(steps);
}

/// One step of Laguerre's method (Newton's once the values are
/// compensated) in a bracket where `q` is monotonic, safeguarded by
/// bisection (a step leaving the bracket, or not at least halving the
/// previous step, is replaced by [`split`]), given the plain Horner
/// `(q, q', q''/2, bound)` at `lane.x`. `Some(root)` once converged.
#[inline(always)]
fn newton_step(
    q: &Poly,
    lane: &mut Lane,
    mut f: f64,
    mut df: f64,
    mut half_d2: f64,
    mut bound: f64,
    precise: bool,
) -> Option<f64> {
    let x = lane.x;
    lane.iters += 1;
    if lane.iters > 100 {
        return Some(x);
    }
    // Once plain Horner's value is within its error bound its sign is
    // noise (a tight cluster makes that region wide). For the returned roots
    // (`precise`) the value is from there on computed by compensated Horner,
    // accurate to u^2 cond; for critical points the noise level is enough.
    if lane.compensated {
        (f, df, bound) = compensated_body(q.coeffs(), x);
        half_d2 = f64::NAN;
    }
    if f.abs() <= bound {
        if lane.compensated || !precise {
            return Some(x);
        }
        lane.compensated = true;
        (f, df, bound) = compensated_body(q.coeffs(), x);
        half_d2 = f64::NAN;
        if f.abs() <= bound {
            return Some(x);
        }
    }
    // Which end x replaces is a coin flip to the branch predictor, and a
    // mispredicted branch also discards the other lanes' overlapped work:
    // select by bit mask instead.
    let to_a = ((f < 0.0) == lane.a_negative) as u64;
    let m = to_a.wrapping_neg();
    let xb = x.to_bits();
    let a = f64::from_bits((xb & m) | (lane.a.to_bits() & !m));
    let b = f64::from_bits((lane.b.to_bits() & m) | (xb & !m));
    (lane.a, lane.b) = (a, b);
    let newton = if !half_d2.is_nan() {
        laguerre_step(q.degree() as f64, f, df, half_d2)
    } else {
        f / df
    };
    if newton.abs() <= 2.0 * UNIT_ROUNDOFF * x.abs() {
        // Converged to an ulp. (Checked before the bracket test: with
        // the bracket end at x itself, this step could fall outside.)
        return Some(x - newton);
    }
    let mut xn = x - newton;
    // NaN (df == 0) fails the comparison and falls back to bisection.
    if !(xn > a && xn < b) || (xn - x).abs() > 0.5 * lane.last_step {
        xn = split(a, b);
    }
    let step = (xn - x).abs();
    // Superlinear convergence: after a step below 1e-11 |x| the error is
    // far below an ulp (for simple roots), so stop without another
    // evaluation; the bracket width test covers bisection steps.
    // Both stop earlier once the error left after this step, extrapolated
    // quadratically from the last two steps (`step * (step / last_step)^2`),
    // is below `CRIT_TOL` / `TOP_TOL` (from the second step on: the first
    // "last step" is the bracket width). Saves 0.2-0.5 iterations per
    // bracket; no change in the misses measured (with the extrapolation
    // allowed on the first step, misses rose to 1-2 %).
    let tol = if precise { TOP_TOL } else { CRIT_TOL };
    let predicted_done =
        lane.iters >= 2 && step * step * step <= tol * xn.abs() * lane.last_step * lane.last_step;
    let converged = step <= 1e-11 * xn.abs() + f64::MIN_POSITIVE
        || b - a <= 2.0 * UNIT_ROUNDOFF * xn.abs() + f64::MIN_POSITIVE;
    if predicted_done || converged {
        if precise && !lane.compensated {
            // The last digits: one Newton step on the compensated value.
            // (Not clamped to the bracket: its ends came from plain
            // signs, themselves off by the plain noise. A step beyond
            // 1e-8 relative is not a last-digit correction: refused.)
            let (f, df, _) = compensated_body(q.coeffs(), xn);
            let correction = f / df;
            if correction.abs() <= 1e-8 * xn.abs() {
                return Some(xn - correction);
            }
            if !converged {
                // The extrapolation misjudged (after a bisection step the
                // "last step" says nothing about the error): a
                // magnitudes-suite root came back 5e-7 off. Iterate on.
                lane.last_step = step;
                lane.x = xn;
                return None;
            }
        }
        return Some(xn);
    }
    lane.last_step = step;
    lane.x = xn;
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solve(p: &Poly, t0: f64, t1: f64, mode: SolveMode) -> Roots {
        let mut r = Roots::new();
        super::solve_into(p, t0, t1, mode, &mut r);
        r
    }

    /// The portable path (CPUs without FMA) against the dispatched one.
    #[test]
    fn portable_path_matches() {
        use crate::bench::suites::{generate, SuiteKind};
        for d in [5, 8, 16] {
            for c in generate(SuiteKind::Random, d, 50, 3) {
                let (mut a, mut b) = (Roots::new(), Roots::new());
                solve_body::<false>(&c.poly, c.t0, c.t1, SolveMode::All, &mut a);
                super::solve_into(&c.poly, c.t0, c.t1, SolveMode::All, &mut b);
                assert_eq!(a.len(), b.len(), "{a:?} {b:?}");
                assert_eq!(c.score(&a, SolveMode::All).missed, 0, "{a:?}");
                // Degree-16 roots are conditioned to ~1e-11: the two
                // paths' roundings differ by that much.
                for (x, y) in a.iter().zip(b.iter()) {
                    assert!((x - y).abs() <= 1e-9 * (1.0 + x.abs()), "{a:?} {b:?}");
                }
            }
        }
    }

    #[test]
    fn finds_all_and_first() {
        let p = Poly::from_roots(&[0.1, 0.2, 0.5, 0.9, 1.5, -0.3]);
        let r = solve(&p, 0.0, 1.0, SolveMode::All);
        assert_eq!(r.len(), 4);
        for (x, e) in r.iter().zip([0.1, 0.2, 0.5, 0.9]) {
            assert!((x - e).abs() < 1e-14, "{r:?}");
        }
        let r = solve(&p, 0.15, 1.0, SolveMode::First);
        assert_eq!(r.len(), 1);
        assert!((r[0] - 0.2).abs() < 1e-14);
    }

    #[test]
    fn tangent_root_is_reported() {
        let p = Poly::from_roots(&[0.3, 0.3, 0.7]);
        let r = solve(&p, 0.0, 1.0, SolveMode::All);
        // Rounded, the double root is a tangent or two reals ~1e-9 apart.
        assert!(r.len() == 2 || r.len() == 3, "{r:?}");
        assert!((r[0] - 0.3).abs() < 1e-7 && (r[r.len() - 1] - 0.7).abs() < 1e-14);
        let p = Poly::from_roots_and_pairs(&[0.7], &[(0.3, 1e-9)]);
        let r = solve(&p, 0.0, 1.0, SolveMode::All);
        assert_eq!(r.len(), 2, "near-tangent pair reported: {r:?}");
    }
}
