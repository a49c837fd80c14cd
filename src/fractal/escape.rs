//! Escape-time sets: the power-n Mandelbulb and a 3D slice of a quaternion
//! Julia set. A point is in the set when its orbit stays within the bailout
//! radius for the given iterations. Outside it, the orbit's escape gives a
//! distance estimate (Hart, Sandin, Kauffman 1989; the Mandelbulb's from
//! its running derivative `dr ← n r^(n-1) dr + 1`), which bounds the
//! distance to the set from below up to the estimate's usual slack, and a
//! potential `ln |z_k|` whose gradient is the surface normal.
//!
//! The iteration step is written once over [`Num`], so the same code runs
//! on `f64` (the escape test and the estimate) and on forward-mode duals
//! (the normal: the gradient of `|z_k|²` through the whole iteration, not a
//! finite difference).

use crate::implicit::dual::{Dual, Num};
use crate::math::DVec3;

/// Squared escape radius that defines the set: an orbit that leaves `|z| =
/// 2` within the iterations is outside (POV-Ray's and the usual
/// definition; beyond 2 every orbit of these maps with `|c| <= 2` diverges).
pub const ESCAPE2: f64 = 4.0;

/// Squared radius to which an escaping orbit is followed before the
/// distance estimate and the normal are read: a large one makes both
/// accurate (the `ln |z|` terms they drop are then small).
pub const BAILOUT2: f64 = 256.0;

/// Extra iterations an escaping orbit may take to reach [`BAILOUT2`].
const FOLLOW: u32 = 16;

/// An escape-time set in 3D.
pub trait EscapeSet: Send + Sync + std::fmt::Debug + 'static {
    fn name(&self) -> &'static str;
    /// Radius of a ball about the origin that holds the set.
    fn radius(&self) -> f64;
    /// `None` if the orbit of `p` stays bounded (in the set), else a lower
    /// estimate of the distance from `p` to the set.
    fn distance(&self, p: DVec3) -> Option<f64>;
    /// Whether the orbit of `p` stays bounded: `distance(p).is_none()`,
    /// but it stops at the escape instead of following the orbit to
    /// [`BAILOUT2`] and forming the estimate.
    fn contains(&self, p: DVec3) -> bool {
        self.distance(p).is_none()
    }
    /// Whether [`EscapeSet::contains4`] and [`EscapeSet::distance4`] cost
    /// about one orbit (their orbits run in SIMD lanes) rather than four.
    fn runs_in_lanes(&self) -> bool {
        false
    }
    /// [`EscapeSet::contains`] of four points at once (sets whose orbit
    /// runs in SIMD lanes override it; the answers are the same bits).
    fn contains4(&self, p: [DVec3; 4]) -> [bool; 4] {
        p.map(|q| self.contains(q))
    }
    /// [`EscapeSet::distance`] of four points at once (the same bits).
    fn distance4(&self, p: [DVec3; 4]) -> [Option<f64>; 4] {
        p.map(|q| self.distance(q))
    }
    /// The gradient at `p` of `|z_k|²` at escape (or after the last
    /// iteration): the direction of the potential's gradient, the normal.
    fn gradient(&self, p: DVec3) -> DVec3;
}

/// `p` as three independent dual variables.
fn seed(p: DVec3) -> [D3; 3] {
    let e = |i: usize| {
        let mut d = [0.0; 3];
        d[i] = 1.0;
        Dual::var(p[i], d)
    };
    [e(0), e(1), e(2)]
}

type D3 = Dual<f64, 3>;

#[derive(Clone, Debug, PartialEq)]
pub struct Mandelbulb {
    pub power: f64,
    pub iterations: u32,
}

impl Mandelbulb {
    /// `z ← z^n + c` in spherical coordinates (White and Nylander's
    /// triplex power): radius `r^n`, angles times `n`.
    #[inline]
    fn step<T: Num>(&self, z: [T; 3], c: [T; 3]) -> [T; 3] {
        let [x, y, w] = z;
        let rho2 = x.sqr().add(y.sqr());
        let r2 = rho2.add(w.sqr());
        let theta = rho2.sqrt().atan2(w).mul_c(self.power);
        let phi = y.atan2(x).mul_c(self.power);
        let rn = r2.powf(0.5 * self.power);
        let (st, ct) = theta.sin_cos();
        let (sp, cp) = phi.sin_cos();
        [
            rn.mul(st).mul(cp).add(c[0]),
            rn.mul(st).mul(sp).add(c[1]),
            rn.mul(ct).add(c[2]),
        ]
    }
}

impl EscapeSet for Mandelbulb {
    fn name(&self) -> &'static str {
        "mandelbulb"
    }

    fn radius(&self) -> f64 {
        // The power-8 bulb lies within 1.2; lower powers reach farther
        // (power 2 about 1.6).
        if self.power >= 4.0 {
            1.3
        } else {
            2.0
        }
    }

    fn distance(&self, p: DVec3) -> Option<f64> {
        let c = p.to_array();
        let mut z = c;
        let mut dr = 1.0f64;
        let mut escaped = false;
        for k in 0..self.iterations + FOLLOW {
            let r2 = z[0] * z[0] + z[1] * z[1] + z[2] * z[2];
            escaped |= r2 > ESCAPE2;
            if !escaped && k >= self.iterations {
                return None;
            }
            if r2 > BAILOUT2 {
                break;
            }
            let r = r2.sqrt();
            dr = self.power * r.powf(self.power - 1.0) * dr + 1.0;
            z = self.step(z, c);
        }
        let r2 = z[0] * z[0] + z[1] * z[1] + z[2] * z[2];
        escaped |= r2 > ESCAPE2;
        escaped.then(|| {
            let r = r2.sqrt();
            0.5 * r.ln() * r / dr
        })
    }

    fn contains(&self, p: DVec3) -> bool {
        let c = p.to_array();
        let mut z = c;
        for k in 0..=self.iterations {
            if z[0] * z[0] + z[1] * z[1] + z[2] * z[2] > ESCAPE2 {
                return false;
            }
            if k < self.iterations {
                z = self.step(z, c);
            }
        }
        true
    }

    fn gradient(&self, p: DVec3) -> DVec3 {
        let c = seed(p);
        let mut z = c;
        let mut r2 = z[0].sqr().add(z[1].sqr()).add(z[2].sqr());
        for _ in 0..self.iterations + FOLLOW {
            if r2.v > BAILOUT2 {
                break;
            }
            z = self.step(z, c);
            r2 = z[0].sqr().add(z[1].sqr()).add(z[2].sqr());
        }
        DVec3::from_array(r2.d)
    }
}

/// The slice `w = slice` of the quaternion Julia set of `q ← q² + c`.
#[derive(Clone, Debug, PartialEq)]
pub struct QuaternionJulia {
    pub c: [f64; 4],
    pub iterations: u32,
    pub slice: f64,
}

impl QuaternionJulia {
    /// `q²` for `q = (a, b, c, d)`: `(a² - b² - c² - d², 2ab, 2ac, 2ad)`.
    #[inline]
    fn step<T: Num>(&self, q: [T; 4]) -> [T; 4] {
        let [a, b, c, d] = q;
        let two_a = a.mul_c(2.0);
        [
            a.sqr()
                .sub(b.sqr())
                .sub(c.sqr())
                .sub(d.sqr())
                .add_c(self.c[0]),
            two_a.mul(b).add_c(self.c[1]),
            two_a.mul(c).add_c(self.c[2]),
            two_a.mul(d).add_c(self.c[3]),
        ]
    }
}

/// Whether the CPU runs AVX2 (the standard library caches the answer).
fn has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// The Julia set's distance estimate `|q| ln |q| / (2 |q'|)` from the
/// orbit's last `|q|²` and the running `|q'|`.
#[inline]
fn julia_estimate(r2: f64, dq: f64) -> f64 {
    let r = r2.sqrt();
    0.5 * r * r.ln() / dq
}

/// One quaternion per lane of four AVX2 registers (the components), and
/// the squares of its components.
#[cfg(target_arch = "x86_64")]
mod lanes {
    use std::arch::x86_64::*;

    pub type Quat = [__m256d; 4];

    /// `(a², b², c², d²)`, and `|q|²` summed in the scalar code's order.
    #[inline(always)]
    pub unsafe fn norm2(q: &Quat) -> (Quat, __m256d) {
        let sq = q.map(|v| _mm256_mul_pd(v, v));
        let r2 = _mm256_add_pd(_mm256_add_pd(_mm256_add_pd(sq[0], sq[1]), sq[2]), sq[3]);
        (sq, r2)
    }

    /// `q² + c` from `q` and its squared components, each operation the
    /// scalar [`super::QuaternionJulia`] step's.
    #[inline(always)]
    pub unsafe fn square_plus(q: &Quat, sq: &Quat, c: &Quat) -> Quat {
        let two_a = _mm256_mul_pd(q[0], _mm256_set1_pd(2.0));
        [
            _mm256_add_pd(
                _mm256_sub_pd(_mm256_sub_pd(_mm256_sub_pd(sq[0], sq[1]), sq[2]), sq[3]),
                c[0],
            ),
            _mm256_add_pd(_mm256_mul_pd(two_a, q[1]), c[1]),
            _mm256_add_pd(_mm256_mul_pd(two_a, q[2]), c[2]),
            _mm256_add_pd(_mm256_mul_pd(two_a, q[3]), c[3]),
        ]
    }

    /// A forward-mode dual number `(v, ∂x, ∂y, ∂z)` in one register, the
    /// value in lane 0: the layout of [`super::D3`]'s operations below,
    /// each the scalar [`crate::implicit::dual::Dual`] operation's
    /// arithmetic in the same order.
    pub type Dual = __m256d;

    /// `v` in all four lanes.
    #[inline(always)]
    unsafe fn value(a: Dual) -> Dual {
        _mm256_permute4x64_pd::<0>(a)
    }

    /// `a · b`: value `a.v b.v`, derivatives `a.d b.v + a.v b.d`.
    #[inline(always)]
    pub unsafe fn dual_mul(a: Dual, b: Dual) -> Dual {
        let left = _mm256_mul_pd(a, value(b));
        let sum = _mm256_add_pd(left, _mm256_mul_pd(value(a), b));
        _mm256_blend_pd::<0b0001>(sum, left)
    }

    /// `a²`: value `a.v a.v`, derivatives `a.d (2 a.v)`.
    #[inline(always)]
    pub unsafe fn dual_sqr(a: Dual) -> Dual {
        let v = value(a);
        let d = _mm256_mul_pd(a, _mm256_mul_pd(v, _mm256_set1_pd(2.0)));
        _mm256_blend_pd::<0b0001>(d, _mm256_mul_pd(a, v))
    }

    /// `a + c` for a constant: the derivatives untouched (not `d + 0`,
    /// which would turn a `-0` into `+0`).
    #[inline(always)]
    pub unsafe fn dual_add_c(a: Dual, c: f64) -> Dual {
        _mm256_blend_pd::<0b0001>(a, _mm256_add_pd(a, _mm256_set_pd(0.0, 0.0, 0.0, c)))
    }

    /// The points' quaternions `(x, y, z, slice)`, point `i` in lane `i`.
    #[inline(always)]
    pub unsafe fn points(p: [glam::DVec3; 4], slice: f64) -> Quat {
        let lane =
            |f: fn(&glam::DVec3) -> f64| _mm256_set_pd(f(&p[3]), f(&p[2]), f(&p[1]), f(&p[0]));
        [
            lane(|v| v.x),
            lane(|v| v.y),
            lane(|v| v.z),
            _mm256_set1_pd(slice),
        ]
    }
}

impl QuaternionJulia {
    /// [`EscapeSet::contains4`] in AVX2 registers: each quaternion
    /// component of the four orbits in one register, every operation the
    /// scalar one (IEEE multiply, add and subtract, in the same order; the
    /// ordered `>` is false for NaN as the scalar test is).
    ///
    /// # Safety
    /// The CPU must support AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn orbits_avx2(&self, p: [DVec3; 4]) -> [bool; 4] {
        use std::arch::x86_64::*;
        let mut q = lanes::points(p, self.slice);
        let c = self.c.map(|v| _mm256_set1_pd(v));
        let escape = _mm256_set1_pd(ESCAPE2);
        let mut inside = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
        for k in 0..=self.iterations {
            let (sq, r2) = lanes::norm2(&q);
            let escaped = _mm256_cmp_pd::<_CMP_GT_OQ>(r2, escape);
            inside = _mm256_andnot_pd(escaped, inside);
            if _mm256_movemask_pd(inside) == 0 {
                break;
            }
            if k < self.iterations {
                q = lanes::square_plus(&q, &sq, &c);
            }
        }
        let m = _mm256_movemask_pd(inside);
        std::array::from_fn(|i| m & (1 << i) != 0)
    }

    /// [`EscapeSet::distance4`] in AVX2 registers. A lane stops where the
    /// scalar loop returns or breaks: its orbit and `|q'|` are then kept
    /// (blended), so the final `|q|²` is the one the scalar code reads; the
    /// estimate's square root and logarithm run per lane in the scalar code
    /// ([`julia_estimate`]).
    ///
    /// # Safety
    /// The CPU must support AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn distances_avx2(&self, p: [DVec3; 4]) -> [Option<f64>; 4] {
        use std::arch::x86_64::*;
        let mut q = lanes::points(p, self.slice);
        let c = self.c.map(|v| _mm256_set1_pd(v));
        let (escape, bailout, two) = (
            _mm256_set1_pd(ESCAPE2),
            _mm256_set1_pd(BAILOUT2),
            _mm256_set1_pd(2.0),
        );
        let mut dq = _mm256_set1_pd(1.0);
        let mut escaped = _mm256_setzero_pd();
        let mut inside = _mm256_setzero_pd();
        let mut live = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
        for k in 0..self.iterations + FOLLOW {
            let (sq, r2) = lanes::norm2(&q);
            // A lane that has stopped keeps its orbit, so this changes
            // nothing for it that is read later.
            escaped = _mm256_or_pd(escaped, _mm256_cmp_pd::<_CMP_GT_OQ>(r2, escape));
            if k >= self.iterations {
                let now_inside = _mm256_andnot_pd(escaped, live);
                inside = _mm256_or_pd(inside, now_inside);
                live = _mm256_andnot_pd(now_inside, live);
            }
            live = _mm256_andnot_pd(_mm256_cmp_pd::<_CMP_GT_OQ>(r2, bailout), live);
            if _mm256_movemask_pd(live) == 0 {
                break;
            }
            let grown = _mm256_mul_pd(dq, _mm256_mul_pd(two, _mm256_sqrt_pd(r2)));
            dq = _mm256_blendv_pd(dq, grown, live);
            let next = lanes::square_plus(&q, &sq, &c);
            for (v, n) in q.iter_mut().zip(next) {
                *v = _mm256_blendv_pd(*v, n, live);
            }
        }
        let (_, r2) = lanes::norm2(&q);
        escaped = _mm256_or_pd(escaped, _mm256_cmp_pd::<_CMP_GT_OQ>(r2, escape));
        let (mut r2s, mut dqs) = ([0.0; 4], [0.0; 4]);
        _mm256_storeu_pd(r2s.as_mut_ptr(), r2);
        _mm256_storeu_pd(dqs.as_mut_ptr(), dq);
        let (inside, escaped) = (_mm256_movemask_pd(inside), _mm256_movemask_pd(escaped));
        std::array::from_fn(|i| {
            (inside & (1 << i) == 0 && escaped & (1 << i) != 0)
                .then(|| julia_estimate(r2s[i], dqs[i]))
        })
    }
}

#[cfg(target_arch = "x86_64")]
impl QuaternionJulia {
    /// [`EscapeSet::gradient`] with each dual number in one AVX2 register
    /// ([`lanes::Dual`]): the same operations as the scalar duals, so the
    /// same bits.
    ///
    /// # Safety
    /// The CPU must support AVX2.
    #[target_feature(enable = "avx2")]
    unsafe fn gradient_avx2(&self, p: DVec3) -> DVec3 {
        use lanes::{dual_add_c, dual_mul, dual_sqr};
        use std::arch::x86_64::*;
        let mut q = [
            _mm256_set_pd(0.0, 0.0, 1.0, p.x),
            _mm256_set_pd(0.0, 1.0, 0.0, p.y),
            _mm256_set_pd(1.0, 0.0, 0.0, p.z),
            _mm256_set_pd(0.0, 0.0, 0.0, self.slice),
        ];
        let norm2 = |sq: &[__m256d; 4]| {
            _mm256_add_pd(_mm256_add_pd(_mm256_add_pd(sq[0], sq[1]), sq[2]), sq[3])
        };
        let mut sq = q.map(|v| dual_sqr(v));
        let mut r2 = norm2(&sq);
        for _ in 0..self.iterations + FOLLOW {
            if _mm256_cvtsd_f64(r2) > BAILOUT2 {
                break;
            }
            let two_a = _mm256_mul_pd(q[0], _mm256_set1_pd(2.0));
            let a = _mm256_sub_pd(_mm256_sub_pd(_mm256_sub_pd(sq[0], sq[1]), sq[2]), sq[3]);
            q = [
                dual_add_c(a, self.c[0]),
                dual_add_c(dual_mul(two_a, q[1]), self.c[1]),
                dual_add_c(dual_mul(two_a, q[2]), self.c[2]),
                dual_add_c(dual_mul(two_a, q[3]), self.c[3]),
            ];
            sq = q.map(|v| dual_sqr(v));
            r2 = norm2(&sq);
        }
        let mut out = [0.0; 4];
        _mm256_storeu_pd(out.as_mut_ptr(), r2);
        DVec3::new(out[1], out[2], out[3])
    }
}

impl EscapeSet for QuaternionJulia {
    fn name(&self) -> &'static str {
        "julia"
    }

    fn radius(&self) -> f64 {
        // |q| > max(2, |c|) escapes: the set lies within that ball.
        let c = self.c.iter().map(|v| v * v).sum::<f64>().sqrt();
        2f64.max(c) + 1e-9
    }

    fn distance(&self, p: DVec3) -> Option<f64> {
        let mut q = [p.x, p.y, p.z, self.slice];
        // |q'| is a product of |2q| factors: |q q'| = |q| |q'| for quaternions.
        let mut dq = 1.0f64;
        let mut escaped = false;
        for k in 0..self.iterations + FOLLOW {
            let r2: f64 = q.iter().map(|v| v * v).sum();
            escaped |= r2 > ESCAPE2;
            if !escaped && k >= self.iterations {
                return None;
            }
            if r2 > BAILOUT2 {
                break;
            }
            dq *= 2.0 * r2.sqrt();
            q = self.step(q);
        }
        let r2: f64 = q.iter().map(|v| v * v).sum();
        escaped |= r2 > ESCAPE2;
        escaped.then(|| julia_estimate(r2, dq))
    }

    fn contains(&self, p: DVec3) -> bool {
        let mut q = [p.x, p.y, p.z, self.slice];
        for k in 0..=self.iterations {
            if q.iter().map(|v| v * v).sum::<f64>() > ESCAPE2 {
                return false;
            }
            if k < self.iterations {
                q = self.step(q);
            }
        }
        true
    }

    /// With AVX2, whose lanes run the orbits side by side.
    fn runs_in_lanes(&self) -> bool {
        has_avx2()
    }

    /// Four orbits side by side, each lane with exactly the scalar
    /// [`QuaternionJulia::distance`]'s operations.
    fn distance4(&self, p: [DVec3; 4]) -> [Option<f64>; 4] {
        #[cfg(target_arch = "x86_64")]
        if has_avx2() {
            // SAFETY: the CPU has AVX2 (checked just above).
            return unsafe { self.distances_avx2(p) };
        }
        p.map(|q| self.distance(q))
    }

    /// Four orbits side by side, each lane with exactly the scalar
    /// [`QuaternionJulia::contains`]'s operations (so the same bits); a lane
    /// stops counting at its escape, the loop when all have escaped.
    fn contains4(&self, p: [DVec3; 4]) -> [bool; 4] {
        #[cfg(target_arch = "x86_64")]
        if has_avx2() {
            // SAFETY: the CPU has AVX2 (checked just above).
            return unsafe { self.orbits_avx2(p) };
        }
        p.map(|q| self.contains(q))
    }

    fn gradient(&self, p: DVec3) -> DVec3 {
        #[cfg(target_arch = "x86_64")]
        if has_avx2() {
            // SAFETY: the CPU has AVX2 (checked just above).
            return unsafe { self.gradient_avx2(p) };
        }
        self.gradient_scalar(p)
    }
}

impl QuaternionJulia {
    /// [`EscapeSet::gradient`] in scalar duals.
    fn gradient_scalar(&self, p: DVec3) -> DVec3 {
        let [x, y, z] = seed(p);
        let mut q = [x, y, z, D3::konst(self.slice)];
        let norm2 = |q: &[D3; 4]| q[0].sqr().add(q[1].sqr()).add(q[2].sqr()).add(q[3].sqr());
        let mut r2 = norm2(&q);
        for _ in 0..self.iterations + FOLLOW {
            if r2.v > BAILOUT2 {
                break;
            }
            q = self.step(q);
            r2 = norm2(&q);
        }
        DVec3::from_array(r2.d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both lane routines answer exactly as the scalar ones, for points
    /// on both sides of the surface, far away, and not a number: the escape
    /// test, the distance estimate and the gradient (bit for bit).
    #[test]
    fn four_orbits_at_once_match_one_at_a_time() {
        let set = QuaternionJulia {
            c: [-0.2, 0.6, 0.2, 0.0],
            iterations: 12,
            slice: 0.0,
        };
        let mut rng = crate::bench::suites::Rng::new(5);
        let (mut inside, mut estimates, mut gradients) = (0, 0, 0);
        let bits = |d: [Option<f64>; 4]| d.map(|v| v.map(f64::to_bits));
        for k in 0..3000 {
            let mut p = [0; 4].map(|_| {
                DVec3::new(
                    rng.range(-1.5, 1.5),
                    rng.range(-1.5, 1.5),
                    rng.range(-1.5, 1.5),
                )
            });
            if k % 100 == 0 {
                p[k / 100 % 4] = DVec3::new(f64::NAN, 0.0, 0.0);
            }
            if k % 77 == 0 {
                p[1] = DVec3::splat(1e200);
            }
            if k % 5 == 0 {
                p[3] = p[2];
            }
            if k % 13 == 0 {
                // A negative zero in a derivative, which `d + 0` would lose.
                p[0] = DVec3::new(-0.0, -0.0, -0.0);
                p[2].y = -0.0;
            }
            let want = p.map(|q| set.contains(q));
            let want_d = p.map(|q| set.distance(q));
            inside += want.iter().filter(|&&b| b).count();
            estimates += want_d.iter().flatten().count();
            assert_eq!(set.contains4(p), want, "{k}: {p:?}");
            for q in p {
                let same =
                    |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
                let (g, s) = (set.gradient(q), set.gradient_scalar(q));
                assert!((0..3).all(|i| same(g[i], s[i])), "{k}: {q:?}: {g:?} {s:?}");
                gradients += g.is_finite() as usize;
            }
            assert_eq!(bits(set.distance4(p)), bits(want_d), "{k}: {p:?}");
            #[cfg(target_arch = "x86_64")]
            if has_avx2() {
                // SAFETY: checked just above.
                unsafe {
                    assert_eq!(set.orbits_avx2(p), want, "{k}: {p:?}");
                    assert_eq!(bits(set.distances_avx2(p)), bits(want_d), "{k}: {p:?}");
                }
            }
        }
        // Both answers occur often enough to test.
        assert!(inside > 400 && inside < 11600, "{inside}");
        assert!(estimates > 400, "{estimates}");
        assert!(gradients > 4000, "{gradients}");
    }
}
