"""Design studies beyond the paper: pluck maps, load and coupling, nonlinearity
(`plectrum.design.maps`), global sensitivity (`plectrum.design.sensitivity`), the best design
under limits (`plectrum.design.optimum`), your own device in SI (`plectrum.design.devices`) and
the choice of interface circuit (`plectrum.design.circuit_study`), and how many beam modes a
device needs (`plectrum.design.modes_study`). Every name of the six is importable from
``plectrum.design``."""

from . import circuit_study, devices, maps, modes_study, optimum, sensitivity
from .circuit_study import *  # noqa: F403
from .devices import *  # noqa: F403
from .maps import *  # noqa: F403
from .modes_study import *  # noqa: F403
from .optimum import *  # noqa: F403
from .sensitivity import *  # noqa: F403

__all__ = [*maps.__all__, *sensitivity.__all__, *optimum.__all__, *devices.__all__,
           *circuit_study.__all__, *modes_study.__all__]
