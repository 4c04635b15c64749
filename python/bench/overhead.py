"""Benchmark: the per-call overhead of the Python package, and arrays by continuation.

1. A scalar `shellindent.tension_field(10.0)` (a cold solve: from the onset Δ_c by
   continuation, then the profiles and the dataclass) against the same Rust call,
   `TensionField::default().solve_depth(10.0, None)`, timed inside the extension over the
   same compiled code with the GIL released. Interleaved rounds, best of each; both timed
   by the CPU time of the calling thread (the solve runs on it), which a shared machine's
   load disturbs far less than the wall time (printed too). Criterion: the Python call
   within 10 % of the Rust call.
2. An array of 200 depths in (Δ_c, 100] solved by one continuation, against 200 cold solves
   (estimated from cold solves at 5 of those depths, spread over the range).

Run: python python/bench/overhead.py [--rounds N]   (prints the load average, too)
"""

import argparse
import os
import time

import numpy as np

import shellindent as si
from shellindent import _native


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=5, help="interleaved rounds (default 5)")
    a = ap.parse_args()
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    si.tension_field(10.0)  # the onset Δ_c, computed once per process, out of the way

    rust, py, rust_wall, py_wall = [], [], [], []
    for _ in range(a.rounds):
        c0 = time.thread_time()
        rust_wall.append(_native._time_tension_field(10.0, 1))
        rust.append(time.thread_time() - c0)
        c0, t0 = time.thread_time(), time.perf_counter()
        si.tension_field(10.0)
        py.append(time.thread_time() - c0)
        py_wall.append(time.perf_counter() - t0)
    r, p = min(rust), min(py)
    print(f"scalar tension_field(10.0), CPU time: Rust {r * 1e3:.1f} ms, Python {p * 1e3:.1f} ms, "
          f"ratio {p / r:.3f} (criterion ≤ 1.10: {'met' if p / r <= 1.10 else 'NOT met'}); "
          f"wall time: Rust {min(rust_wall) * 1e3:.1f} ms, Python {min(py_wall) * 1e3:.1f} ms, "
          f"ratio {min(py_wall) / min(rust_wall):.3f}")

    dc = si.onset().delta_c
    depths = dc + np.geomspace(1e-2, 100.0 - dc, 200)
    c0 = time.thread_time()
    arr = si.tension_field(depths)
    t_arr = time.thread_time() - c0
    sample = depths[[20, 60, 100, 140, 199]]
    cold = []
    for d in sample:
        c0 = time.thread_time()
        _native._time_tension_field(float(d), 1)
        cold.append(time.thread_time() - c0)
    est = np.mean(cold) * len(depths)
    print(f"200 depths in ({dc:.4f}, 100], CPU time: one continuation {t_arr:.2f} s "
          f"({t_arr / len(depths) * 1e3:.1f} ms a depth); 200 cold solves ≈ {est:.1f} s "
          f"(mean of cold solves at Δ = {', '.join(f'{d:.3g}' for d in sample)}: "
          f"{np.mean(cold) * 1e3:.0f} ms); ratio {est / t_arr:.1f}")
    assert len(arr.force) == 200
    print(f"load average {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
