"""plectrum: a plucked piezoelectric energy harvester (Sensors 2023, 23(13), 5978).

Quick use::

    import plectrum
    res = plectrum.single_pluck(plectrum.baseline(), speed=24.0)
    res.separation_time, res.impulse, res.rms_voltage
"""

import hashlib as _hashlib
import os as _os
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path as _Path


def _numba_cache_dir() -> str:
    """One numba cache per checkout, one subfolder per version of the library's source.

    numba's cache notices edits to a kernel's own file but not to the kernels it calls in other
    modules, so a folder keyed by a hash of every module keeps a stale kernel from loading.
    The base is NUMBA_CACHE_DIR if set (make and Snakemake set <checkout>/.numba_cache), else
    <checkout>/.numba_cache for a source checkout, else numba's default next to the package.
    """
    here = _Path(__file__).resolve().parent
    digest = _hashlib.sha256()
    for f in sorted(here.glob("*.py")):
        digest.update(f.read_bytes())
    base = _os.environ.get("NUMBA_CACHE_DIR")
    if base is None:
        checkout = here.parents[1]
        base = str(checkout / ".numba_cache") if (checkout / "pyproject.toml").exists() \
            else str(here / "__pycache__")
    return _os.path.join(base, "plectrum-" + digest.hexdigest()[:12])


if not _os.environ.get("PLECTRUM_NUMBA_CACHE_SET"):  # children inherit the folder as it is
    _os.environ["NUMBA_CACHE_DIR"] = _numba_cache_dir()
    _os.environ["PLECTRUM_NUMBA_CACHE_SET"] = "1"

from .parameters import ParameterError, Parameters, SimulationError, baseline  # noqa: E402

# The drivers and results load on first use (PEP 562), so `import plectrum` and the command
# line's --help do not pay for numba and pandas until a simulation runs.
_LAZY = {"single_pluck": "simulate", "periodic_pluck": "simulate", "SinglePluck": "results",
         "PeriodicPluck": "results"}


def __getattr__(name):
    import importlib

    if name in _LAZY:
        value = getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = value
        return value
    if not name.startswith("_") and (_Path(__file__).parent / f"{name}.py").exists():
        return importlib.import_module(f".{name}", __name__)  # plectrum.simulate, ...
    raise AttributeError(f"module 'plectrum' has no attribute {name!r}")


try:
    __version__ = version("plectrum")
except PackageNotFoundError:  # a source tree that was never installed
    __version__ = "0+unknown"

__all__ = [
    "Parameters",
    "ParameterError",
    "PeriodicPluck",
    "SimulationError",
    "SinglePluck",
    "__version__",
    "baseline",
    "periodic_pluck",
    "single_pluck",
]
