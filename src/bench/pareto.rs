//! The Pareto front of measured points, every objective to be minimised
//! (run time and each error), shared by the benchmarks.

/// Whether `q` dominates `p`: no worse in every objective and better in
/// one. A NaN objective compares as worse than any number, so a point
/// without a measurement never dominates one with it.
pub fn dominates(q: &[f64], p: &[f64]) -> bool {
    let key = |v: f64| if v.is_nan() { f64::INFINITY } else { v };
    let mut better = false;
    for (&a, &b) in q.iter().zip(p) {
        let (a, b) = (key(a), key(b));
        if a > b {
            return false;
        }
        better |= a < b;
    }
    better
}

/// For each point, whether no other point dominates it.
pub fn front(points: &[Vec<f64>]) -> Vec<bool> {
    points
        .iter()
        .map(|p| !points.iter().any(|q| dominates(q, p)))
        .collect()
}

/// [`front`] within each group of points with equal `groups[i]`.
pub fn front_by_group<K: PartialEq>(groups: &[K], points: &[Vec<f64>]) -> Vec<bool> {
    (0..points.len())
        .map(|i| {
            !(0..points.len()).any(|j| groups[j] == groups[i] && dominates(&points[j], &points[i]))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dominated_points_leave_the_front_and_ties_stay() {
        let pts = vec![
            vec![1.0, 3.0],
            vec![2.0, 1.0],
            vec![2.0, 3.0],
            vec![1.0, 3.0],
            vec![0.5, f64::NAN],
        ];
        assert_eq!(front(&pts), [true, true, false, true, true]);
        assert!(!dominates(&[0.5, f64::NAN], &[1.0, 3.0]));
        let groups = [0, 0, 1, 1, 1];
        assert_eq!(
            front_by_group(&groups, &pts),
            [true, true, false, true, true]
        );
        assert_eq!(front_by_group(&[0, 1], &pts[1..3]), [true, true]);
    }
}
