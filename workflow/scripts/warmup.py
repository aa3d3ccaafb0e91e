"""Compile (or load from NUMBA_CACHE_DIR) one kernel family before the jobs that use it."""

from plectrum.warmup import warm

sm = snakemake  # noqa: F821
family = sm.wildcards.family
seconds = warm(family)
with open(sm.log[0], "w") as fh:
    fh.write(f"numba warm-up {family} (compile or cache load): {seconds:.2f} s\n")
