"""Compile (or load from the numba cache) the kernels of one family before parallel jobs start.

A *family* is the set of kernels one method or batch path calls. The workflow runs one warm-up
job per family a target needs (``workflow/rules/warmup.smk``), so ``snakemake fig3`` compiles
only what fig3's jobs call, and parallel jobs load those kernels from the cache instead of
compiling them at once. ``benchmarks/compile.py`` measures each family's compile cost.

Only public drivers are called, so a family follows the library wherever its kernels live::

    python -m plectrum.warmup rk exact      # warm two families, print what each cost
"""

from __future__ import annotations

import sys
import time
import warnings
from functools import partial

__all__ = ["FAMILIES", "warm"]


def _single(method, gammas):
    import numpy as np

    import plectrum
    from plectrum.kernels.metrics import max_abs_sampled

    # a map's cells run by this method take their max |x| from the samples (from Python)
    max_abs_sampled(np.linspace(0.0, 1.0, 5), np.zeros(5), np.zeros(1))
    base = plectrum.baseline()
    for gamma in gammas:
        b = base.replace(gamma=gamma)
        plectrum.single_pluck(b, speed=24.0, t_end=5.0, method=method)  # sampled series
        plectrum.single_pluck(b, speed=24.0, t_end=5.0, n_samples=2, method=method)  # summary
        plectrum.periodic_pluck(b, omega=0.17, revolutions=1, method=method)


def _exact():
    import numpy as np

    import plectrum
    from plectrum.kernels import exact

    _single("exact", (0.0,))
    exact.ExactPluck(plectrum.baseline()).series(24.0, 3.0, np.linspace(0.0, 5.0, 11))


def _sweep_exact():
    import numpy as np

    import plectrum
    from plectrum.kernels import exact

    exact.sweep(plectrum.baseline(), np.array([20.0, 30.0]), np.array([1.0, 3.0]), t_end=5.0)


def _batch(gamma):
    import plectrum
    from plectrum import circuits
    from plectrum.batch import periodic_batch

    base = plectrum.baseline().replace(gamma=gamma)
    periodic_batch(base, [0.05, 0.17], 3.0, 2)
    if gamma == 0.0:  # a circuit's exact cells are kernels of their own (taylor's take any)
        periodic_batch(base, [0.05, 0.17], 3.0, 2, circuit=circuits.Battery(0.05))


# family -> what compiles it; the names are the workflow's warm-up targets
FAMILIES = {
    "rk": partial(_single, "rk", (0.0, 0.01)),
    "taylor": partial(_single, "taylor", (0.0, 0.01)),
    "exact": _exact,
    # at gamma > 0 mdtm also runs a taylor reference: a rule using it asks for taylor too
    "mdtm": partial(_single, "mdtm", (0.0,)),
    "sweep_exact": _sweep_exact,
    "batch_exact": partial(_batch, 0.0),
    "batch_taylor": partial(_batch, 0.01),
}


def warm(family: str) -> float:
    """Compile or load the kernels of ``family`` by tiny runs of the public drivers.

    Warnings of those runs (e.g. mdtm's accuracy warning) are silenced.

    Parameters
    ----------
    family : str
        A key of `FAMILIES` [ND]: rk, taylor, exact, mdtm, sweep_exact, batch_exact,
        batch_taylor.

    Returns
    -------
    float
        Wall time of the warm-up [s] (compile, or load from the numba cache).

    Raises
    ------
    KeyError
        For a name that is not a family (the message lists the families).
    """
    if family not in FAMILIES:
        raise KeyError(f"unknown warm-up family {family!r}: one of {', '.join(FAMILIES)}")
    t0 = time.perf_counter()
    with warnings.catch_warnings():  # a deliberate tiny run: accuracy warnings are not faults
        warnings.simplefilter("ignore")
        FAMILIES[family]()
    return time.perf_counter() - t0


def main(argv=None) -> int:
    names = list(sys.argv[1:] if argv is None else argv) or list(FAMILIES)
    for name in names:
        print(f"numba warm-up {name}: {warm(name):.2f} s (compile or cache load)", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
