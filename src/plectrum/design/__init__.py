"""Design studies beyond the paper: pluck maps, load and coupling, nonlinearity
(:mod:`.maps`), global sensitivity (:mod:`.sensitivity`), the best design under limits
(:mod:`.optimum`), your own device in SI (:mod:`.devices`) and the choice of interface
circuit (:mod:`.circuit_study`). Every name of the five is importable from
``plectrum.design``."""

from . import circuit_study, devices, maps, optimum, sensitivity
from .circuit_study import *  # noqa: F403
from .devices import *  # noqa: F403
from .maps import *  # noqa: F403
from .optimum import *  # noqa: F403
from .sensitivity import *  # noqa: F403

__all__ = [*maps.__all__, *sensitivity.__all__, *optimum.__all__, *devices.__all__,
           *circuit_study.__all__]
