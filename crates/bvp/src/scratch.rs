//! Reuse of large work arrays between solves.
//!
//! The collocation Jacobian and its factorization need arrays of `O(m n²)` numbers for every
//! Newton solve; allocating them afresh each time costs more in page faults than the
//! arithmetic on small problems. Arrays are taken from and returned to a small per-thread
//! pool instead.

use std::cell::RefCell;

thread_local! {
    static POOL: RefCell<Vec<Vec<f64>>> = const { RefCell::new(Vec::new()) };
}

/// A zeroed array of `len` numbers, from the pool when one is large enough.
pub(crate) fn take(len: usize) -> Vec<f64> {
    let mut v = POOL
        .with(|p| {
            let mut p = p.borrow_mut();
            let best = p
                .iter()
                .enumerate()
                .filter(|(_, v)| v.capacity() >= len)
                .min_by_key(|(_, v)| v.capacity())
                .map(|(i, _)| i);
            best.map(|i| p.swap_remove(i))
        })
        .unwrap_or_default();
    v.clear();
    v.resize(len, 0.0);
    v
}

/// Return an array to the pool (which keeps the 12 largest).
pub(crate) fn give(v: Vec<f64>) {
    if v.capacity() < 1024 {
        return;
    }
    POOL.with(|p| {
        let mut p = p.borrow_mut();
        p.push(v);
        if p.len() > 12 {
            let smallest = p
                .iter()
                .enumerate()
                .min_by_key(|(_, v)| v.capacity())
                .map(|(i, _)| i);
            if let Some(i) = smallest {
                p.swap_remove(i);
            }
        }
    });
}
