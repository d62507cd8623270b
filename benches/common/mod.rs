//! What the benchmarks that time runs share: medians, percentiles, and the step timings the
//! nodes write (`lashsim_bus::Timing`).

#![allow(dead_code)]

/// The median of `v`.
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The 50th and 99th percentiles of `v`.
pub fn percentiles(mut v: Vec<f64>) -> (f64, f64) {
    v.sort_by(f64::total_cmp);
    (v[v.len() / 2], v[(v.len() * 99) / 100])
}

/// A node's step timings: step → CLOCK_MONOTONIC ns.
pub fn read_marks(path: &std::path::Path) -> std::collections::BTreeMap<u64, u64> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| {
            let mut it = l.split(' ');
            (it.next().unwrap().parse().unwrap(), it.next().unwrap().parse().unwrap())
        })
        .collect()
}
