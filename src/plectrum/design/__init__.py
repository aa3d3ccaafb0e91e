"""Design studies beyond the paper: pluck maps, load and coupling, nonlinearity
(:mod:`.maps`), global sensitivity (:mod:`.sensitivity`) and the best design under limits
(:mod:`.optimum`). Every name of the three is importable from ``plectrum.design``."""

from . import maps, optimum, sensitivity
from .maps import *  # noqa: F403
from .optimum import *  # noqa: F403
from .sensitivity import *  # noqa: F403

__all__ = [*maps.__all__, *sensitivity.__all__, *optimum.__all__]
