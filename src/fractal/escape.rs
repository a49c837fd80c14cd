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
pub trait EscapeSet: Send + Sync + std::fmt::Debug {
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
        escaped.then(|| {
            let r = r2.sqrt();
            0.5 * r * r.ln() / dq
        })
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

    fn gradient(&self, p: DVec3) -> DVec3 {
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
