"""The harvester as a beam: its layers and the two sections they make (SI units).

A substrate of length L whose clamped end is covered over L_p by two identical
piezoelectric layers (Tables 1 and A1): the covered and bare segments each have their own
bending stiffness EI and mass per length m (`Harvester.covered`, `Harvester.bare`).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from ..parameters import ParameterError

__all__ = ["Harvester", "Layer"]


@dataclass(frozen=True)
class Layer:
    """One layer of the beam, in SI units (a harvester file gives mm and GPa).

    Attributes
    ----------
    length : float
        Length from the clamp [m].
    width : float
        Width [m].
    thickness : float
        Thickness of one layer [m].
    density : float
        Density [kg/m^3].
    youngs_modulus : float
        Young's modulus [Pa].
    """

    length: float  # m
    width: float  # m
    thickness: float  # m
    density: float  # kg/m^3
    youngs_modulus: float  # Pa


@dataclass(frozen=True)
class Harvester:
    """A bimorph cantilever: substrate plus two identical piezoelectric layers from the clamp
    (SI units; read from a harvester file by `load_harvester`).

    Validated when built: every layer field finite and > 0, the piezo no longer than the
    substrate (a `ParameterError` names the field).

    Attributes
    ----------
    name : str
        The harvester's name [ND] (the tables: "1", "A1").
    substrate : Layer
        The substrate [ND] (SI fields).
    piezo : Layer
        One of the two identical piezoelectric layers [ND], from the clamp.
    e31 : float
        Piezoelectric coefficient |e31| [C/m^2] (its magnitude is what enters theta^2).
    eps33 : float
        The layers' permittivity eps33 (plane stress) [F/m].
    source : str, default ""
        Where the values come from [ND].
    damping_ratio : float, default 0.0073
        zeta of the first mode [ND] (eta = 2 zeta).
    tip_mass : float, default 0
        A point mass at the free end [kg] (its rotary inertia neglected).
    damping_ratios : tuple of float, default ()
        Measured zeta of modes 1, 2, ... [ND] (its first is ``damping_ratio``); empty: every
        mode has ``damping_ratio``. A mode beyond the list has the list's last value
        (`damping_of`).
    """

    name: str
    substrate: Layer
    piezo: Layer
    e31: float  # C/m^2 (magnitude is what enters theta^2)
    eps33: float  # F/m
    source: str = ""
    damping_ratio: float = 0.0073  # zeta of the first mode (eta = 2 zeta)
    tip_mass: float = 0.0  # kg, a point mass at the free end
    damping_ratios: tuple = ()  # measured zeta per mode (the first is damping_ratio)

    def __post_init__(self):
        for part in ("substrate", "piezo"):
            for key, value in asdict(getattr(self, part)).items():
                if not (math.isfinite(value) and value > 0):
                    raise ParameterError(f"{part}.{key}", value, "must be finite and > 0")
        if not (math.isfinite(self.tip_mass) and self.tip_mass >= 0):
            raise ParameterError("tip_mass", self.tip_mass, "must be finite and >= 0")
        if self.damping_ratios and self.damping_ratios[0] != self.damping_ratio:
            raise ParameterError("damping_ratios", self.damping_ratios,
                                 "must start with damping_ratio (mode 1)")
        if self.piezo.length > self.substrate.length:
            raise ParameterError("piezo.length", self.piezo.length,
                                 "must not exceed the substrate length")

    # -- sections ---------------------------------------------------------------------------
    @property
    def covered(self) -> tuple[float, float]:
        """(EI [N m^2], m [kg/m]) of the segment with both piezo layers (perfect bonding,
        symmetric)."""
        s, p = self.substrate, self.piezo
        ei = s.youngs_modulus * s.width * s.thickness**3 / 12.0 + 2.0 * p.youngs_modulus * (
            p.width * p.thickness**3 / 12.0
            + p.width * p.thickness * (0.5 * (s.thickness + p.thickness)) ** 2)
        m = s.density * s.width * s.thickness + 2.0 * p.density * p.width * p.thickness
        return ei, m

    def damping_of(self, n_modes: int) -> tuple[float, ...]:
        """zeta of modes 1 … n_modes [ND]: the measured ones, the last measured value beyond
        them (``damping_ratio`` for every mode when none is listed)."""
        given = self.damping_ratios or (self.damping_ratio,)
        return tuple(given[min(i, len(given) - 1)] for i in range(n_modes))

    @property
    def bare(self) -> tuple[float, float]:
        """(EI [N m^2], m [kg/m]) of the substrate alone, beyond the piezo layers."""
        s = self.substrate
        return (s.youngs_modulus * s.width * s.thickness**3 / 12.0,
                s.density * s.width * s.thickness)
