"""Compile (or load from NUMBA_CACHE_DIR) every kernel once before the parallel jobs start."""

import time

import plectrum

t0 = time.perf_counter()
base = plectrum.baseline()
for method in ("rk", "taylor", "mdtm"):
    plectrum.single_pluck(base, speed=24.0, t_end=5.0, method=method)
plectrum.periodic_pluck(base, omega=0.17, revolutions=1)
with open(snakemake.log[0], "w") as fh:  # noqa: F821
    fh.write(f"numba warm-up (compile or cache load): {time.perf_counter() - t0:.2f} s\n")
