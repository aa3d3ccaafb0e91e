"""plectrum: a plucked piezoelectric energy harvester (Sensors 2023, 23(13), 5978).

Quick use::

    import plectrum
    res = plectrum.single_pluck(plectrum.baseline(), speed=24.0)
    res.separation_time, res.impulse, res.rms_voltage
"""

from importlib.metadata import PackageNotFoundError, version

from .parameters import ParameterError, Parameters, baseline
from .results import PeriodicPluck, SinglePluck
from .simulate import SimulationError, periodic_pluck, single_pluck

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
