//! How many instances of each plant: a real forest floor holds many small
//! plants for each big tree, so plant `i` with `T_i` triangles gets a share
//! of the instances proportional to `T_i^-α`. `α = 1` gives every plant
//! the same instanced triangles; a target total fixes `α` by bisection
//! (the total falls as `α` grows, from every plant equally often at
//! `α = 0` toward all instances on the smallest plant).

/// Instances per plant summing to `total`, every plant at least once, the
/// rest shared by `T_i^-α` with largest-remainder rounding (ties to the
/// lower index, so the split is a function of its inputs).
pub fn counts(triangles: &[u64], total: u64, alpha: f64) -> Vec<u64> {
    let n = triangles.len() as u64;
    assert!(n > 0 && total >= n);
    let rest = total - n;
    // Weights relative to the smallest plant keep `T^-α` finite for any α.
    let t_min = triangles.iter().copied().min().unwrap_or(1).max(1) as f64;
    let w: Vec<f64> = triangles
        .iter()
        .map(|&t| (t.max(1) as f64 / t_min).powf(-alpha))
        .collect();
    let sum: f64 = w.iter().sum();
    let exact: Vec<f64> = w.iter().map(|x| rest as f64 * x / sum).collect();
    let mut c: Vec<u64> = exact.iter().map(|x| x.floor() as u64).collect();
    let short = rest - c.iter().sum::<u64>();
    let mut order: Vec<usize> = (0..c.len()).collect();
    order.sort_by(|&a, &b| {
        let fa = exact[a] - exact[a].floor();
        let fb = exact[b] - exact[b].floor();
        fb.total_cmp(&fa).then(a.cmp(&b))
    });
    for &i in order.iter().take(short as usize) {
        c[i] += 1;
    }
    c.iter().map(|x| x + 1).collect()
}

/// Instanced triangles of a split.
pub fn instanced(triangles: &[u64], counts: &[u64]) -> u64 {
    triangles.iter().zip(counts).map(|(t, c)| t * c).sum()
}

/// The `α` in `[-4, 8]` whose split comes closest to `target` instanced
/// triangles (the ends when the target is out of reach).
pub fn alpha_for(triangles: &[u64], total: u64, target: u64) -> f64 {
    let (mut lo, mut hi) = (-4.0f64, 8.0f64);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if instanced(triangles, &counts(triangles, total, mid)) > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let err = |a: f64| instanced(triangles, &counts(triangles, total, a)).abs_diff(target);
    if err(lo) <= err(hi) {
        lo
    } else {
        hi
    }
}
