"""plectrum: a plucked piezoelectric energy harvester (Sensors 2023, 23(13), 5978).

Quick use::

    import plectrum
    res = plectrum.single_pluck(plectrum.baseline(), speed=24.0)
    res.separation_time, res.impulse, res.rms_voltage
"""

__version__ = "0.1.0"

from .parameters import ParameterError, Parameters, baseline
from .simulate import PeriodicPluck, SimulationError, SinglePluck, periodic_pluck, single_pluck

__all__ = [
    "Parameters",
    "ParameterError",
    "PeriodicPluck",
    "SimulationError",
    "SinglePluck",
    "baseline",
    "periodic_pluck",
    "single_pluck",
]
