//! Keyframed parameters for deformable blobs (the lecture's "deformable
//! models": move skeleton points, change `a_i`, `d`, `b`, `τ`, transforms).
//!
//! A [`Track`] holds keys `(time, values)` sorted by time and is sampled at
//! the scene time (frame / fps) when the scene is loaded, so every frame is
//! an ordinary static scene and rendering stays deterministic. Before the
//! first key and after the last the end values hold. Interpolation is
//! linear or Catmull-Rom: a cubic Hermite segment per key interval with the
//! tangents `(p[k+1] - p[k-1]) / (t[k+1] - t[k-1])` (one-sided at the ends),
//! which passes through every key and is C¹ for uneven key spacing too.

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interp {
    Linear,
    CatmullRom,
    /// Holds each key's value until the next key.
    Step,
}

impl Interp {
    pub fn parse(s: &str) -> Option<Interp> {
        match s {
            "linear" => Some(Interp::Linear),
            "catmull-rom" => Some(Interp::CatmullRom),
            "step" => Some(Interp::Step),
            _ => None,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Track {
    pub interp: Interp,
    /// `(time, values)`, strictly increasing times, equal value counts.
    pub keys: Vec<(f64, Vec<f64>)>,
}

impl Track {
    /// Keys must be non-empty with strictly increasing times and equal
    /// lengths (the decoder checks and reports positions).
    pub fn new(interp: Interp, keys: Vec<(f64, Vec<f64>)>) -> Self {
        debug_assert!(!keys.is_empty());
        Track { interp, keys }
    }

    pub fn sample(&self, t: f64) -> Vec<f64> {
        let k = &self.keys;
        if t <= k[0].0 || k.len() == 1 {
            return k[0].1.clone();
        }
        let last = k.len() - 1;
        if t >= k[last].0 {
            return k[last].1.clone();
        }
        // k[i].0 <= t < k[i + 1].0
        let i = k.partition_point(|(kt, _)| *kt <= t) - 1;
        let (t0, p0) = (&k[i].0, &k[i].1);
        let (t1, p1) = (&k[i + 1].0, &k[i + 1].1);
        let dt = t1 - t0;
        let u = (t - t0) / dt;
        match self.interp {
            Interp::Step => p0.clone(),
            Interp::Linear => p0.iter().zip(p1).map(|(a, b)| a + u * (b - a)).collect(),
            Interp::CatmullRom => {
                let tangent = |j: usize| -> Vec<f64> {
                    let (lo, hi) = (j.saturating_sub(1), (j + 1).min(last));
                    let span = k[hi].0 - k[lo].0;
                    k[hi]
                        .1
                        .iter()
                        .zip(&k[lo].1)
                        .map(|(b, a)| (b - a) / span)
                        .collect()
                };
                let (m0, m1) = (tangent(i), tangent(i + 1));
                let (u2, u3) = (u * u, u * u * u);
                let h00 = 2.0 * u3 - 3.0 * u2 + 1.0;
                let h10 = u3 - 2.0 * u2 + u;
                let h01 = -2.0 * u3 + 3.0 * u2;
                let h11 = u3 - u2;
                (0..p0.len())
                    .map(|c| h00 * p0[c] + h10 * dt * m0[c] + h01 * p1[c] + h11 * dt * m1[c])
                    .collect()
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_through_keys() {
        let keys = vec![
            (0.0, vec![0.0, 1.0]),
            (1.0, vec![1.0, 1.0]),
            (3.0, vec![0.0, 2.0]),
        ];
        for interp in [Interp::Linear, Interp::CatmullRom, Interp::Step] {
            let tr = Track::new(interp, keys.clone());
            for (t, v) in &keys {
                assert_eq!(&tr.sample(*t), v, "{interp:?}");
            }
            assert_eq!(tr.sample(-1.0), vec![0.0, 1.0]);
            assert_eq!(tr.sample(9.0), vec![0.0, 2.0]);
        }
        let lin = Track::new(Interp::Linear, keys.clone());
        assert_eq!(lin.sample(0.5), vec![0.5, 1.0]);
        assert_eq!(lin.sample(2.0), vec![0.5, 1.5]);
        // Catmull-Rom is C¹ at a key.
        let cr = Track::new(Interp::CatmullRom, keys);
        let h = 1e-6;
        let left = (cr.sample(1.0)[0] - cr.sample(1.0 - h)[0]) / h;
        let right = (cr.sample(1.0 + h)[0] - cr.sample(1.0)[0]) / h;
        assert!((left - right).abs() < 1e-4, "{left} {right}");
    }
}
