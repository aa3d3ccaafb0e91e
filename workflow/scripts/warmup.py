"""Compile (or load from NUMBA_CACHE_DIR) every kernel once before the parallel jobs start.

Only public drivers are called, each through every method it offers, so the warm-up follows
the library wherever its kernels live."""

import time

import numpy as np

import plectrum
from plectrum import linear
from plectrum.batch import periodic_batch
from plectrum.simulate import METHODS

t0 = time.perf_counter()
base = plectrum.baseline()
for method in METHODS:
    plectrum.single_pluck(base, speed=24.0, t_end=5.0, method=method)  # sampled series
    plectrum.single_pluck(base, speed=24.0, t_end=5.0, n_samples=2, method=method)  # summary
    if method != "exact":  # exact is the gamma = 0 method
        plectrum.single_pluck(base.replace(gamma=0.01), speed=24.0, t_end=5.0, method=method)
    plectrum.periodic_pluck(base, omega=0.17, revolutions=1, method=method)
plectrum.simulate.pluck_sweep(base, speeds=[20.0, 30.0], t_end=5.0)
plectrum.simulate.pluck_sweep(base, overlaps=[1.0, 2.0], t_end=5.0)
linear.sweep(base, np.array([20.0, 30.0]), np.array([1.0, 3.0]), t_end=5.0)
linear.ExactPluck(base).series(24.0, 3.0, np.linspace(0.0, 5.0, 11))
for b in (base, base.replace(gamma=0.01)):  # the batch kernels (design maps)
    periodic_batch(b, [0.05, 0.17], 3.0, 2)
with open(snakemake.log[0], "w") as fh:  # noqa: F821
    fh.write(f"numba warm-up (compile or cache load): {time.perf_counter() - t0:.2f} s\n")
