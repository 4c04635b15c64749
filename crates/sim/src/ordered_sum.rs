//! Sums over the faces of the shell, computed in parallel but added in a fixed order.
//!
//! Rayon's `sum` and `reduce` split an index range where a thread steals work, so the
//! association of a floating-point sum, and with it its last bits, depends on the thread
//! schedule. The energies, the enclosed volume and the gas work p (V_infl − V) would then
//! differ in the last digits between two runs of the same configuration (the program's and
//! the Python package's, a run and its resume), and the gas work of the inflated state
//! itself would not be exactly zero. Here the terms are added in blocks of a fixed length,
//! one block per task, and the blocks' sums in index order: the result depends on the terms
//! alone, not on the schedule or the number of threads.

use rayon::prelude::*;

/// Terms per block (one parallel task).
const BLOCK: usize = 512;

/// Σ_{i < n} term(i), componentwise, in an order fixed by `n` alone.
pub fn ordered_sum<const K: usize>(n: usize, term: impl Fn(usize) -> [f64; K] + Sync) -> [f64; K] {
    let blocks: Vec<[f64; K]> = (0..n.div_ceil(BLOCK))
        .into_par_iter()
        .map(|b| {
            let mut s = [0.0; K];
            for i in b * BLOCK..((b + 1) * BLOCK).min(n) {
                let t = term(i);
                for k in 0..K {
                    s[k] += t[k];
                }
            }
            s
        })
        .collect();
    let mut total = [0.0; K];
    for s in &blocks {
        for k in 0..K {
            total[k] += s[k];
        }
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Terms of mixed signs over twelve decades, whose floating-point sum depends on the
    /// order of addition.
    fn term(i: usize) -> [f64; 2] {
        let sign = if i % 3 == 0 { -1.0 } else { 1.0 };
        let t = sign * 10f64.powi((i % 13) as i32 - 6) / (1.0 + i as f64).sqrt();
        [t, t.abs()]
    }

    #[test]
    fn the_sum_does_not_depend_on_the_threads() {
        let n = 40_000;
        let run = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("pool")
                .install(|| ordered_sum(n, term))
        };
        let one = run(1);
        for threads in [2, 3, 4, 7] {
            for _ in 0..5 {
                let s = run(threads);
                assert_eq!(s[0].to_bits(), one[0].to_bits(), "{threads} threads");
                assert_eq!(s[1].to_bits(), one[1].to_bits(), "{threads} threads");
            }
        }
        // and it is the sum: against compensated (Kahan) summation in index order
        let (mut s, mut c) = (0.0f64, 0.0f64);
        for i in 0..n {
            let y = term(i)[0] - c;
            let t = s + y;
            c = (t - s) - y;
            s = t;
        }
        let scale: f64 = (0..n).map(|i| term(i)[1]).sum();
        assert!((one[0] - s).abs() <= 1e-14 * scale, "{} vs {s}", one[0]);
    }

    #[test]
    fn empty_and_short_ranges() {
        assert_eq!(ordered_sum(0, term), [0.0, 0.0]);
        assert_eq!(ordered_sum(1, term), term(0));
    }
}
