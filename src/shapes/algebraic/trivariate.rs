//! Trivariate polynomials `F(x, y, z) = Σ c_ijk x^i y^j z^k` of total
//! degree at most [`MAX_DEGREE`], expanded once at load, and the two ways of
//! forming the univariate `F(o + t d)` per ray:
//!
//! * [`Trivariate::ray_poly_naive`]: substitution term by term, multiplying
//!   the precomputed powers `(o_x + t d_x)^i (o_y + t d_y)^j (o_z + t d_z)^k`
//!   (O(terms · n²)).
//! * [`NestedHorner::ray_poly`]: Horner in t over the coefficient tensor
//!   nested as `Σ_i X^i Σ_j Y^j Σ_k c_ijk Z^k`, with `X = o_x + t d_x` etc.:
//!   each Horner step multiplies a univariate polynomial by a linear one
//!   (O(terms · n), sparse in i and j).
//!
//! `benches/primitives.rs` measures both (`docs/benchmarks.md`); the nested
//! Horner form is faster at every degree we measured and is what
//! [`super::Algebraic`] uses.

use std::collections::BTreeMap;

use crate::math::float::gamma;
use crate::math::DVec3;
use crate::poly::{Poly, MAX_DEGREE};

/// Exponents `[i, j, k]` of `x^i y^j z^k`.
pub type Monomial = [u8; 3];

/// A sparse trivariate polynomial; zero coefficients are never stored.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trivariate {
    terms: BTreeMap<Monomial, f64>,
}

fn deg(m: &Monomial) -> usize {
    m.iter().map(|&e| e as usize).sum()
}

impl Trivariate {
    pub fn constant(c: f64) -> Self {
        let mut t = Self::default();
        t.add_term([0, 0, 0], c);
        t
    }

    /// `x`, `y` or `z` for `axis` 0, 1, 2.
    pub fn variable(axis: usize) -> Self {
        let mut m = [0u8; 3];
        m[axis] = 1;
        let mut t = Self::default();
        t.add_term(m, 1.0);
        t
    }

    pub fn from_terms(terms: impl IntoIterator<Item = (Monomial, f64)>) -> Self {
        let mut t = Self::default();
        for (m, c) in terms {
            t.add_term(m, c);
        }
        t
    }

    fn add_term(&mut self, m: Monomial, c: f64) {
        let v = self.terms.entry(m).or_insert(0.0);
        *v += c;
        if *v == 0.0 {
            self.terms.remove(&m);
        }
    }

    pub fn terms(&self) -> impl Iterator<Item = (Monomial, f64)> + '_ {
        self.terms.iter().map(|(m, c)| (*m, *c))
    }

    pub fn term_count(&self) -> usize {
        self.terms.len()
    }

    /// Total degree (0 for constants and for the zero polynomial).
    pub fn degree(&self) -> usize {
        self.terms.keys().map(deg).max().unwrap_or(0)
    }

    /// `Some(c)` if the polynomial is the constant `c` (0 if empty).
    pub fn as_constant(&self) -> Option<f64> {
        match self.terms.len() {
            0 => Some(0.0),
            1 => self.terms.get(&[0, 0, 0]).copied(),
            _ => None,
        }
    }

    pub fn is_finite(&self) -> bool {
        self.terms.values().all(|c| c.is_finite())
    }

    pub fn add(&self, o: &Self) -> Self {
        let mut r = self.clone();
        for (m, c) in o.terms() {
            r.add_term(m, c);
        }
        r
    }

    pub fn scale(&self, k: f64) -> Self {
        Self::from_terms(self.terms().map(|(m, c)| (m, c * k)))
    }

    /// The product; the caller checks `deg(a) + deg(b) <= MAX_DEGREE`.
    pub fn mul(&self, o: &Self) -> Self {
        let mut r = Self::default();
        for (ma, ca) in self.terms() {
            for (mb, cb) in o.terms() {
                let m = [ma[0] + mb[0], ma[1] + mb[1], ma[2] + mb[2]];
                r.add_term(m, ca * cb);
            }
        }
        r
    }

    /// `self^n` by repeated squaring; the caller checks the degree.
    pub fn pow(&self, n: u32) -> Self {
        let mut unlimited = u64::MAX;
        self.pow_within(n, &mut unlimited)
            .expect("an unlimited budget")
    }

    /// The cost [`Trivariate::mul`] takes: one term product per pair.
    pub fn mul_cost(&self, o: &Self) -> u64 {
        self.terms.len() as u64 * o.terms.len() as u64
    }

    /// `self^n`, each multiplication paid from `budget` (in term products,
    /// [`Trivariate::mul_cost`]) before it is done; `None`, with nothing
    /// more spent, when the next one costs more than is left.
    pub fn pow_within(&self, mut n: u32, budget: &mut u64) -> Option<Self> {
        let mut pay = |a: &Self, b: &Self| {
            let cost = a.mul_cost(b);
            *budget = budget.checked_sub(cost)?;
            Some(())
        };
        let mut base = self.clone();
        let mut acc = Self::constant(1.0);
        while n > 0 {
            if n & 1 == 1 {
                pay(&acc, &base)?;
                acc = acc.mul(&base);
            }
            n >>= 1;
            if n > 0 {
                pay(&base, &base)?;
                base = base.mul(&base);
            }
        }
        Some(acc)
    }

    /// `∂F/∂x_axis`.
    pub fn derivative(&self, axis: usize) -> Self {
        Self::from_terms(self.terms().filter(|(m, _)| m[axis] > 0).map(|(m, c)| {
            let mut d = m;
            d[axis] -= 1;
            (d, c * m[axis] as f64)
        }))
    }

    /// `F(p)` with its running error bound `gamma(2n + 3) Σ |c| |p^m|`.
    pub fn eval_with_bound(&self, p: DVec3) -> (f64, f64) {
        let n = self.degree();
        sum_terms(self.terms(), &powers(p, n), n)
    }

    pub fn eval(&self, p: DVec3) -> f64 {
        self.eval_with_bound(p).0
    }

    /// Naive per-ray substitution (the benchmark's baseline).
    pub fn ray_poly_naive(&self, o: DVec3, d: DVec3) -> Poly {
        let n = self.degree();
        // pows[axis][e] = (o_axis + t d_axis)^e, degree e.
        let mut pows = [[[0.0f64; MAX_DEGREE + 1]; MAX_DEGREE + 1]; 3];
        for axis in 0..3 {
            pows[axis][0][0] = 1.0;
            for e in 1..=n {
                let (prev, cur) = pows[axis].split_at_mut(e);
                let (p, c) = (&prev[e - 1], &mut cur[0]);
                for m in 0..=e {
                    let hi = if m > 0 { p[m - 1] * d[axis] } else { 0.0 };
                    c[m] = p[m] * o[axis] + hi;
                }
            }
        }
        let mut out = [0.0; MAX_DEGREE + 1];
        let mut xy = [0.0; MAX_DEGREE + 1];
        for (m, c) in self.terms() {
            let (i, j, k) = (m[0] as usize, m[1] as usize, m[2] as usize);
            let (px, py, pz) = (&pows[0][i], &pows[1][j], &pows[2][k]);
            xy[..=i + j].fill(0.0);
            for a in 0..=i {
                for b in 0..=j {
                    xy[a + b] += px[a] * py[b];
                }
            }
            for a in 0..=i + j {
                let w = c * xy[a];
                for b in 0..=k {
                    out[a + b] += w * pz[b];
                }
            }
        }
        Poly::new(&out[..=n])
    }
}

/// `[p^0, p^1, ..., p^n]` componentwise.
/// `Σ c p^m` over `terms` from the powers `pw` of `p`, with the error
/// bound of a degree-`n` polynomial (see [`Trivariate::eval_with_bound`]).
#[inline]
fn sum_terms(
    terms: impl Iterator<Item = (Monomial, f64)>,
    pw: &[DVec3; MAX_DEGREE + 1],
    n: usize,
) -> (f64, f64) {
    let (mut f, mut mag) = (0.0, 0.0);
    for (m, c) in terms {
        let v = c * pw[m[0] as usize].x * pw[m[1] as usize].y * pw[m[2] as usize].z;
        f += v;
        mag += v.abs();
    }
    (f, gamma(2 * n + 3) * mag)
}

/// A [`Trivariate`] flattened for evaluation at hit points: its terms in
/// the map's order (so sums round exactly as [`Trivariate::eval_with_bound`]
/// does) and its degree, without walking the map per call.
#[derive(Clone, Debug)]
pub struct TermList {
    degree: usize,
    terms: Vec<(Monomial, f64)>,
}

impl TermList {
    pub fn new(f: &Trivariate) -> Self {
        Self {
            degree: f.degree(),
            terms: f.terms().collect(),
        }
    }

    pub fn degree(&self) -> usize {
        self.degree
    }

    pub fn memory_bytes(&self) -> usize {
        std::mem::size_of_val(self.terms.as_slice())
    }

    /// `F(p)`, as [`Trivariate::eval`].
    pub fn eval(&self, p: DVec3) -> f64 {
        self.eval_with_bound(&powers(p, self.degree)).0
    }

    /// [`Trivariate::eval_with_bound`] from `powers(p, n)` of any
    /// `n >= self.degree()` (the same values: each power is the product
    /// of the ones below it).
    #[inline]
    pub fn eval_with_bound(&self, pw: &[DVec3; MAX_DEGREE + 1]) -> (f64, f64) {
        sum_terms(self.terms.iter().copied(), pw, self.degree)
    }
}

/// `[1, p, p², ...]` componentwise, up to `p^n`.
pub fn powers(p: DVec3, n: usize) -> [DVec3; MAX_DEGREE + 1] {
    let mut pw = [DVec3::ONE; MAX_DEGREE + 1];
    for e in 1..=n.min(MAX_DEGREE) {
        pw[e] = pw[e - 1] * p;
    }
    pw
}

/// A univariate polynomial of degree below `N` being built by Horner steps
/// (`N` small for low degrees: less to clear and to bound-check).
#[derive(Clone, Copy)]
struct Acc<const N: usize> {
    c: [f64; N],
    deg: usize,
}

impl<const N: usize> Acc<N> {
    const ZERO: Self = Self {
        c: [0.0; N],
        deg: 0,
    };

    /// `self *= (c0 + c1 t)^e`.
    #[inline(always)]
    fn mul_linear_pow(&mut self, c0: f64, c1: f64, e: usize) {
        for _ in 0..e {
            let n = (self.deg + 1).min(N - 1);
            self.c[n] = self.c[n - 1] * c1;
            for m in (1..n).rev() {
                self.c[m] = self.c[m] * c0 + self.c[m - 1] * c1;
            }
            self.c[0] *= c0;
            self.deg = n;
        }
    }

    /// `self += other`.
    #[inline(always)]
    fn add(&mut self, o: &Self) {
        for m in 0..=o.deg {
            self.c[m] += o.c[m];
        }
        self.deg = self.deg.max(o.deg);
    }
}

/// The coefficient tensor nested for Horner in t: groups by descending
/// `i`, then descending `j`, each holding its dense z-coefficients.
#[derive(Clone, Debug, PartialEq)]
pub struct NestedHorner {
    /// `(i, start, end)` into `ys`.
    xs: Vec<(u8, u32, u32)>,
    /// `(j, start, len)` into `zc` (dense in k, constant first).
    ys: Vec<(u8, u32, u32)>,
    zc: Vec<f64>,
    degree: usize,
}

impl NestedHorner {
    pub fn new(f: &Trivariate) -> Self {
        let mut groups: BTreeMap<(u8, u8), Vec<f64>> = BTreeMap::new();
        for (m, c) in f.terms() {
            let v = groups.entry((m[0], m[1])).or_default();
            if v.len() <= m[2] as usize {
                v.resize(m[2] as usize + 1, 0.0);
            }
            v[m[2] as usize] = c;
        }
        let (mut xs, mut ys, mut zc) = (Vec::new(), Vec::new(), Vec::new());
        let mut cur_i: Option<u8> = None;
        for (&(i, j), v) in groups.iter().rev() {
            if cur_i != Some(i) {
                xs.push((i, ys.len() as u32, ys.len() as u32));
                cur_i = Some(i);
            }
            ys.push((j, zc.len() as u32, v.len() as u32));
            zc.extend_from_slice(v);
            xs.last_mut().unwrap().2 = ys.len() as u32;
        }
        Self {
            xs,
            ys,
            zc,
            degree: f.degree(),
        }
    }

    /// `F(o + t d)` by nested Horner in t.
    pub fn ray_poly(&self, o: DVec3, d: DVec3) -> Poly {
        // Quadrics to quartics (most surfaces) in small accumulators; the
        // arithmetic is the same at any size.
        if self.degree <= 4 {
            self.ray_poly_in::<5>(o, d)
        } else {
            self.ray_poly_in::<{ MAX_DEGREE + 1 }>(o, d)
        }
    }

    #[inline(always)]
    fn ray_poly_in<const N: usize>(&self, o: DVec3, d: DVec3) -> Poly {
        let mut ax = Acc::<N>::ZERO;
        let mut prev_i: Option<u8> = None;
        for &(i, ys0, ys1) in &self.xs {
            if let Some(pi) = prev_i {
                ax.mul_linear_pow(o.x, d.x, (pi - i) as usize);
            }
            prev_i = Some(i);
            let mut ay = Acc::<N>::ZERO;
            let mut prev_j: Option<u8> = None;
            for &(j, z0, zn) in &self.ys[ys0 as usize..ys1 as usize] {
                if let Some(pj) = prev_j {
                    ay.mul_linear_pow(o.y, d.y, (pj - j) as usize);
                }
                prev_j = Some(j);
                // Horner over z: b = Σ_k zc[k] Z^k.
                let zs = &self.zc[z0 as usize..(z0 + zn) as usize];
                let mut az = Acc::<N>::ZERO;
                az.c[0] = zs[zs.len() - 1];
                for &c in zs[..zs.len() - 1].iter().rev() {
                    az.mul_linear_pow(o.z, d.z, 1);
                    az.c[0] += c;
                }
                ay.add(&az);
            }
            ay.mul_linear_pow(o.y, d.y, prev_j.unwrap_or(0) as usize);
            ax.add(&ay);
        }
        ax.mul_linear_pow(o.x, d.x, prev_i.unwrap_or(0) as usize);
        Poly::new(&ax.c[..=self.degree.min(N - 1)])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Trivariate {
        // (x + 2y - z)^3 + 3 x y^2 z - 5 z^2 + 0.5
        let l = Trivariate::variable(0)
            .add(&Trivariate::variable(1).scale(2.0))
            .add(&Trivariate::variable(2).scale(-1.0));
        l.pow(3)
            .add(&Trivariate::from_terms([
                ([1, 2, 1], 3.0),
                ([0, 0, 2], -5.0),
            ]))
            .add(&Trivariate::constant(0.5))
    }

    #[test]
    fn both_ray_polys_match_pointwise_evaluation() {
        let f = sample();
        let h = NestedHorner::new(&f);
        let (o, d) = (DVec3::new(0.3, -1.2, 0.7), DVec3::new(-0.4, 0.9, 0.25));
        let (a, b) = (f.ray_poly_naive(o, d), h.ray_poly(o, d));
        for &t in &[-1.0, 0.0, 0.5, 2.0] {
            let want = f.eval(o + t * d);
            assert!((a.eval(t) - want).abs() < 1e-12 * (1.0 + want.abs()));
            assert!((b.eval(t) - want).abs() < 1e-12 * (1.0 + want.abs()));
        }
    }

    #[test]
    fn derivative_and_pow() {
        let x = Trivariate::variable(0);
        let p = x.pow(5).scale(2.0);
        assert_eq!(p.derivative(0), x.pow(4).scale(10.0));
        assert_eq!(p.degree(), 5);
        assert_eq!(Trivariate::constant(0.0).as_constant(), Some(0.0));
    }
}
