"""Timing helpers for a shared, loaded machine.

Contenders run interleaved in rounds so that load from other processes falls on all of them
alike, and each call is timed by the CPU time of this process (``time.process_time``) as well
as the wall clock. On a machine with more runnable processes than cores the wall time of a
call is inflated by the time it waits descheduled, and more so the longer the call (a 2 ms
call is preempted more often than a 0.5 ms one), so the CPU time is the figure reported and
compared: for a single-threaded contender CPU time = the time an idle core would take. A
contender on two threads is compared by its wall time (bench_all's 2-core rows), since its CPU
time adds both threads up.
"""

from __future__ import annotations

import math
import statistics
import time


def once(fn):
    """Wall seconds of one call (the first call of a path: JIT compile or cache load)."""
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


BLOCK_S = 1e-3  # a timed block of back-to-back calls lasts at least this long


def interleaved(fns, rounds, wall=None, block_s=BLOCK_S):
    """Median CPU seconds per call of each callable in ``fns`` (name -> fn), after one
    warm-up call each; round r times every contender once, in a rotated order. A contender's
    timing is a block of k back-to-back calls divided by k, k the smallest count whose block
    lasts >= ``block_s`` (from a second warm-up call; the same rule for every contender): a
    single 30 us call right after another contender's 3 ms runs with cold caches and branch
    predictors (measured: up to 2.7x its warm time), a cost that says more about the order of
    the rounds than about the code. Wall-clock medians are written to ``wall`` if given."""
    names = list(fns)
    reps = {}
    for name in names:
        fns[name]()
        c0 = time.process_time()
        fns[name]()
        reps[name] = max(1, math.ceil(block_s / max(time.process_time() - c0, 1e-7)))
    cpu = {name: [] for name in names}
    clock = {name: [] for name in names}
    for r in range(rounds):
        k = r % len(names)
        for name in names[k:] + names[:k]:
            fn, n = fns[name], reps[name]
            w0, c0 = time.perf_counter(), time.process_time()
            for _ in range(n):
                fn()
            c1, w1 = time.process_time(), time.perf_counter()
            cpu[name].append((c1 - c0) / n)
            clock[name].append((w1 - w0) / n)
    if wall is not None:
        wall.update({name: statistics.median(ts) for name, ts in clock.items()})
    return {name: statistics.median(ts) for name, ts in cpu.items()}


def rounds_for(seconds_per_round, budget, lo=3, hi=41):
    return int(min(hi, max(lo, budget / max(seconds_per_round, 1e-9))))
