"""Design studies beyond the paper: pluck maps, load and coupling, nonlinearity
(:mod:`.maps`), global sensitivity (:mod:`.sensitivity`), the best design under limits
(:mod:`.optimum`) and your own device in SI (:mod:`.devices`). Every name of the four is
importable from ``plectrum.design``."""

from . import devices, maps, optimum, sensitivity
from .devices import *  # noqa: F403
from .maps import *  # noqa: F403
from .optimum import *  # noqa: F403
from .sensitivity import *  # noqa: F403

__all__ = [*maps.__all__, *sensitivity.__all__, *optimum.__all__, *devices.__all__]
