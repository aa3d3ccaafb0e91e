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
    for f in sorted(here.rglob("*.py")):  # every layer folder: a kernel's callees move too
        digest.update(f.relative_to(here).as_posix().encode())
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

from .lazy import submodule_getattr  # noqa: E402
from .parameters import ParameterError, Parameters, SimulationError, baseline  # noqa: E402

_submodules = submodule_getattr(__name__, __file__)

# The drivers and results load on first use (PEP 562), so `import plectrum` and the command
# line's --help do not pay for numba and pandas until a simulation runs.
_LAZY = {"single_pluck": "simulate", "periodic_pluck": "simulate", "pluck_sweep": "simulate",
         "SinglePluck": "results", "PeriodicPluck": "results", "periodic_cells": "batch",
         "exact_sweep": "kernels.exact"}
_LAZY_AS = {"exact_sweep": "sweep"}  # public name -> its name in the module

# The flat modules of plectrum <= 0.x moved into layer folders (docs/architecture.md); the old
# names still import, with a DeprecationWarning, for one release.
MOVED = {
    "columns": "kernels.columns", "contact": "kernels.contact", "passes": "kernels.passes",
    "model": "kernels.model", "metrics": "kernels.metrics", "roots": "kernels.roots",
    "rk": "kernels.rk", "dtm": "kernels.taylor", "steppers": "kernels.steppers",
    "workspace": "kernels.workspace", "closedform": "kernels.closedform",
    "pade": "kernels.pade", "engine": "kernels.engine", "linear": "kernels.exact",
    "mdtm": "kernels.mdtm", "accuracy": "replication.accuracy",
    "errata": "replication.errata", "analysis": "presentation.analysis",
    "scorecard": "presentation.scorecard", "plotting": "presentation.plotting",
    "report": "presentation.report", "design_plots": "presentation.design_plots",
    "design_report": "presentation.design_report",
}


class _MovedFinder:
    """Imports ``plectrum.<old>`` as the module it became (the same module object, so numba's
    kernels and their types exist once), warning that the name is deprecated."""

    @staticmethod
    def find_spec(fullname, path=None, target=None):
        import importlib.util

        head, _, tail = fullname.partition(".")
        if head != __name__ or tail not in MOVED:
            return None
        return importlib.util.spec_from_loader(fullname, _MovedFinder, is_package=False)

    @staticmethod
    def create_module(spec):
        import importlib
        import warnings

        new = f"{__name__}.{MOVED[spec.name.partition('.')[2]]}"
        warnings.warn(f"{spec.name} is now {new}", DeprecationWarning, stacklevel=2)
        module = importlib.import_module(new)
        _MovedFinder._spec = module.__spec__  # the import system overwrites it next
        return module

    @staticmethod
    def exec_module(module):
        module.__spec__ = _MovedFinder._spec


import sys as _sys  # noqa: E402

if not any(isinstance(f, type) and f.__name__ == "_MovedFinder" for f in _sys.meta_path):
    _sys.meta_path.append(_MovedFinder)


def __getattr__(name):
    import importlib

    if name in _LAZY:
        module = importlib.import_module(f".{_LAZY[name]}", __name__)
        value = getattr(module, _LAZY_AS.get(name, name))
        globals()[name] = value
        return value
    if name in MOVED:
        return importlib.import_module(f".{name}", __name__)  # through _MovedFinder
    return _submodules(name)  # plectrum.simulate, plectrum.kernels, ...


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
    "exact_sweep",
    "periodic_cells",
    "periodic_pluck",
    "pluck_sweep",
    "single_pluck",
]
