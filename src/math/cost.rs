//! A deterministic count of the work a ray costs: the unit the cost AOV
//! shows (`render::cost`). Shapes add the steps their searches take — a
//! root finder's iterations, an interval solver's enclosures, a
//! distance-estimate march's steps — as counts they already keep, once per
//! search, never per inner step, so a render that does not read the count
//! pays one thread-local add per search (see docs/benchmarks.md, "Cost
//! counter").
//!
//! A count, not a timer: the same ray costs the same units on any thread
//! and machine, so the AOV is as reproducible as the image.

use std::cell::Cell;

thread_local! {
    static UNITS: Cell<u64> = const { Cell::new(0) };
}

/// Adds `n` units to this thread's count.
#[inline(always)]
pub fn add(n: u64) {
    UNITS.with(|u| u.set(u.get().wrapping_add(n)));
}

/// `f()` and the units it added on this thread. Nests: the units also stay
/// in any enclosing measurement.
pub fn measure<T>(f: impl FnOnce() -> T) -> (T, u64) {
    let before = UNITS.with(Cell::get);
    let value = f();
    (value, UNITS.with(Cell::get).wrapping_sub(before))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn measure_counts_only_inside() {
        add(5);
        let ((), inner) = measure(|| {
            add(3);
            let ((), nested) = measure(|| add(2));
            assert_eq!(nested, 2);
        });
        assert_eq!(inner, 5);
        let ((), none) = measure(|| ());
        assert_eq!(none, 0);
    }
}
