"""The GIL is released during a solve.

Two checks that hold on a loaded machine: (1) while one thread solves, another Python
thread keeps running (a heartbeat), where it stalls completely behind a native call of the
same length that holds the GIL (the control); (2) with two cores, two threads solving at once
take clearly less than twice one solve (serialized by the GIL they would take twice)."""

import os
import threading
import time

import pytest

import shellindent as si
from shellindent import _native

# A tension-field solve at Δ = 4 from cold: a short march of collocation solves (~0.3 s of CPU).
DEPTH = 4.0


def solve():
    si.tension_field(DEPTH)


def heartbeats_during(work):
    """How many times a Python thread woke up (every 1 ms) while `work()` ran, and its
    duration."""
    beats = []
    stop = threading.Event()

    def beat():
        while not stop.is_set():
            beats.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=beat)
    t.start()
    time.sleep(0.05)
    t0 = time.perf_counter()
    work()
    t1 = time.perf_counter()
    stop.set()
    t.join()
    return sum(t0 < b < t1 for b in beats), t1 - t0


def test_other_threads_run_during_a_solve():
    solve()  # the onset (cached per process) out of the way
    n_solve, seconds = heartbeats_during(solve)
    n_held, _ = heartbeats_during(lambda: _native._spin_holding_gil(seconds))
    # Held GIL: the heartbeat cannot run at all (at most the wake-up at entry).
    assert n_held <= 2, n_held
    # Released: it runs throughout (1 ms period; ≥ 5 % of the possible beats).
    assert n_solve >= max(10, 0.05 * seconds * 1000), (n_solve, seconds)


@pytest.mark.skipif((os.cpu_count() or 1) < 2, reason="needs two cores")
def test_two_threads_solve_concurrently():
    """Serialized by the GIL, two solves in two threads would take twice one solve; with it
    released and two free cores, about one. Asserted: the pair used more than 1.3 cores
    (impossible if the GIL serialized it), and the wall ratio < 1.6 (best of two,
    interleaved). Where the ratio is not met on a machine whose load average exceeds its
    cores (no second core free), or although the pair ran concurrently (the two CPUs are
    not independent), the test is skipped with the measured numbers instead: the heartbeat
    test above still proves the release there."""
    solve()

    def timed(n):
        threads = [threading.Thread(target=solve) for _ in range(n)]
        t0, c0 = time.perf_counter(), time.process_time()
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        return time.perf_counter() - t0, time.process_time() - c0

    one, two = [], []
    for _ in range(2):
        one.append(timed(1))
        two.append(timed(2))
    (w1, _), (w2, c2) = min(one), min(two)
    ratio = w2 / w1
    load, cores = os.getloadavg()[0], os.cpu_count() or 1
    report = (
        f"two threads / one thread = {ratio:.2f} (CPU/wall of the pair {c2 / w2:.2f}), "
        f"load average {load:.1f} on {cores} cores"
    )
    print(report)
    if ratio >= 1.6 and load > cores:
        pytest.skip("machine overloaded: " + report)
    # Serialized by the GIL, the pair could not use more than one core: CPU/wall ≤ 1.
    assert c2 / w2 > 1.3, report
    if ratio >= 1.6:
        # Both ran at once (above) but each more slowly: two virtual CPUs that share a core
        # or its memory bandwidth (seen here: ratio 1.61 at CPU/wall 1.63, load 1.9 on 2).
        pytest.skip("threads concurrent, CPUs not independent: " + report)
    assert ratio < 1.6, report
