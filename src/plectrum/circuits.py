"""Interface circuits between the piezo and what it charges (docs/architecture.md, "Circuits").

The piezo voltage is y and the current leaving the piezo into the circuit j, so
y' = -theta_e x' - j (C_p scaled out as in eq. 7); the power into an element at voltage e
carrying j is e j / theta_e. The mechanical equation is unchanged. Every value here is in the
paper's dimensionless units; `from_si` converts a circuit given in volts, farads and
ohms for a harvester (`plectrum.physical`).

* `Resistor` ``(rho)``: j = rho y, eq. (7) (the model every result had before).
* `Battery` ``(voltage, diode_drop)``: a full-wave diode bridge into a constant voltage
  y_b; it conducts while |y| = y_b + y_d and the piezo current flows into it.
* `Storage` ``(capacitance_ratio, load, voltage0, diode_drop)``: the bridge into a
  capacitor c_s = C_s / C_p at y_s, with a load rho_s across it (the harvested energy is the
  load's; the capacitor's c_s y_s^2 / (2 theta_e) is reported apart).
* `SECE` ``(efficiency)``: open circuit, except at each zero of x', where the piezo's
  energy y^2 / (2 theta_e) is extracted (``efficiency`` of it harvested) and y set to 0.
* `SSHI` ``(inversion, voltage, diode_drop)``: the battery circuit, plus y -> -q y at
  each zero of x' (a parallel synchronised switch on an inductor).

Each is a frozen dataclass, validated when built (a `ParameterError` names the field);
`circuit_array` packs one for the kernels (`plectrum.kernels.circuit`).
"""

from __future__ import annotations

import math
from dataclasses import MISSING, asdict, dataclass, fields

import numpy as np

from .parameters import ParameterError

__all__ = ["CIRCUITS", "SI_FIELDS", "SECE", "SSHI", "Battery", "Circuit", "Resistor", "Storage",
           "circuit_array", "from_si", "make_circuit", "resolve", "stored_energy", "to_si"]


def _real(owner, name, value) -> float:
    if isinstance(value, bool | str | bytes):
        raise ParameterError(f"{owner}.{name}", value, "must be a real number")
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{owner}.{name}", value, "must be a real number") from None
    if not math.isfinite(value):
        raise ParameterError(f"{owner}.{name}", value, "must be finite")
    return value


class Circuit:
    """Base of the circuit parameter objects: validation and the kernels' packing."""

    kind = -1  # kernels.circuit kind code
    name = ""
    # eq. (7)'s resistive load, the paper's model: the one place that says which circuit it
    # is (the kernels ask plectrum.kernels.circuit.is_resistor of the packed array)
    is_resistor = False
    _rules: dict = {}  # field -> (test, reason)

    def __post_init__(self):
        owner = type(self).__name__
        for f in fields(self):
            value = _real(owner, f.name, getattr(self, f.name))
            test, reason = self._rules[f.name]
            if not test(value):
                raise ParameterError(f"{owner}.{f.name}", value, reason)
            object.__setattr__(self, f.name, value)

    def as_dict(self) -> dict:
        """The circuit as ``{"circuit": name, field: value, ...}`` (table metadata, JSON)."""
        return {"circuit": self.name, **asdict(self)}

    def label(self) -> str:
        """A short legend label, e.g. ``battery y_b=0.05``."""
        values = ", ".join(f"{f.name}={getattr(self, f.name):.4g}" for f in fields(self))
        return f"{self.name} ({values})"


def _positive(v):
    return v > 0.0


def _nonnegative(v):
    return v >= 0.0


@dataclass(frozen=True)
class Resistor(Circuit):
    """A resistive load across the piezo: j = rho y (eq. 7).

    Parameters
    ----------
    rho : float
        rho = 1 / (R_load C_p omega_n) [ND] (> 0).
    """

    rho: float
    kind = 0
    name = "resistor"
    is_resistor = True
    _rules = {"rho": (_positive, "must be > 0")}


@dataclass(frozen=True)
class Battery(Circuit):
    """A full-wave diode bridge into a constant-voltage sink (a battery): power into the sink
    y_b |x'|, diode loss y_d |x'| while conducting.

    Parameters
    ----------
    voltage : float
        The sink's voltage y_b [V] (> 0).
    diode_drop : float, default 0
        The bridge's drop y_d [V] (>= 0), two diodes in series.
    """

    voltage: float
    diode_drop: float = 0.0
    kind = 1
    name = "battery"
    _rules = {"voltage": (_positive, "must be > 0"),
              "diode_drop": (_nonnegative, "must be >= 0")}


@dataclass(frozen=True)
class Storage(Circuit):
    """A full-wave diode bridge into a storage capacitor with a load across it; the
    harvested energy is the load's, the capacitor's c_s y_s^2 / (2 theta_e) is reported apart.

    Parameters
    ----------
    capacitance_ratio : float
        c_s = C_s / C_p [ND] (> 0).
    load : float
        rho_s = 1 / (R_s C_p omega_n) [ND] (>= 0; 0: no load).
    voltage0 : float, default 0
        The capacitor's voltage y_s at t = 0 [V] (>= 0).
    diode_drop : float, default 0
        The bridge's drop y_d [V] (>= 0).
    """

    capacitance_ratio: float
    load: float
    voltage0: float = 0.0
    diode_drop: float = 0.0
    kind = 2
    name = "storage"
    _rules = {"capacitance_ratio": (_positive, "must be > 0"),
              "load": (_nonnegative, "must be >= 0"),
              "voltage0": (_nonnegative, "must be >= 0"),
              "diode_drop": (_nonnegative, "must be >= 0")}


@dataclass(frozen=True)
class SECE(Circuit):
    """Synchronous electric charge extraction: open circuit, except at every zero of x',
    where the piezo's energy y^2 / (2 theta_e) is taken and y set to 0.

    Parameters
    ----------
    efficiency : float, default 1
        The share of each extraction that is harvested [ND] (0 < e <= 1; the rest is lost).
    """

    efficiency: float = 1.0
    kind = 3
    name = "sece"
    _rules = {"efficiency": (lambda v: 0.0 < v <= 1.0, "must be in (0, 1]")}


@dataclass(frozen=True)
class SSHI(Circuit):
    """Parallel SSHI: the `Battery` circuit, plus y -> -q y at every zero of x'
    (the energy (1 - q^2) y^2 / (2 theta_e) is dissipated in the inductor's loop).

    Parameters
    ----------
    inversion : float
        q in [0, 1) [ND]; q = exp(-pi / (2 Q_L)) for an inductor of quality factor Q_L.
    voltage : float
        The sink's voltage y_b [V] (> 0).
    diode_drop : float, default 0
        The bridge's drop y_d [V] (>= 0).
    """

    inversion: float
    voltage: float
    diode_drop: float = 0.0
    kind = 4
    name = "sshi"
    _rules = {"inversion": (lambda v: 0.0 <= v < 1.0, "must be in [0, 1)"),
              "voltage": (_positive, "must be > 0"),
              "diode_drop": (_nonnegative, "must be >= 0")}


CIRCUITS = {c.name: c for c in (Resistor, Battery, Storage, SECE, SSHI)}

# The kernels' circuit array (kernels.circuit.C_FIELDS): one slot per field of any circuit.
_SLOTS = {"voltage": 1, "diode_drop": 2, "capacitance_ratio": 3, "load": 4, "voltage0": 5,
          "efficiency": 6, "inversion": 7, "rho": 8}


def circuit_array(circuit: Circuit) -> np.ndarray:
    """The circuit packed for the kernels.

    Parameters
    ----------
    circuit : Circuit
        Any circuit [ND].

    Returns
    -------
    numpy.ndarray
        float64, layout `plectrum.kernels.circuit.C_FIELDS` [ND]: the kind code, then
        each field in its own unit ([V] voltages, [ND] ratios).
    """
    out = np.zeros(9)
    out[0] = circuit.kind
    for f in fields(circuit):
        out[_SLOTS[f.name]] = getattr(circuit, f.name)
    return out


def make_circuit(name: str, **values) -> Circuit:
    """A circuit by name and its fields.

    Parameters
    ----------
    name : {"resistor", "battery", "storage", "sece", "sshi"}
        The circuit [ND].
    **values
        Its fields, in the units of its class [V, ND].

    Returns
    -------
    Circuit
        The circuit, validated [ND].

    Raises
    ------
    ParameterError
        An unknown name or field, a missing or bad value, naming it.
    """
    if name not in CIRCUITS:
        raise ParameterError("circuit", name, f"must be one of {', '.join(CIRCUITS)}")
    cls = CIRCUITS[name]
    known = {f.name for f in fields(cls)}
    for key in values:
        if key not in known:
            raise ParameterError(f"{cls.__name__}.{key}", values[key],
                                 f"is not a field of {name} (fields: {', '.join(sorted(known))})")
    required = [f.name for f in fields(cls) if f.default is MISSING]
    for key in required:
        if key not in values:
            raise ParameterError(f"{cls.__name__}.{key}", None, "must be given")
    return cls(**values)


def resolve(params, circuit):
    """The (params, circuit) a driver runs.

    Parameters
    ----------
    params : Parameters
        The model [ND].
    circuit : Circuit or None
        The circuit [ND]; None is ``Resistor(params.rho)``.

    Returns
    -------
    tuple of (Parameters, Circuit)
        The model and the circuit [ND]; a Resistor sets the params' rho, so the result's
        parameters say which load ran.
    """
    if circuit is None:
        return params, Resistor(params.rho)
    if not isinstance(circuit, Circuit):
        raise ParameterError("circuit", circuit, "must be a plectrum.circuits circuit "
                             "(Resistor, Battery, Storage, SECE or SSHI)")
    if circuit.is_resistor and circuit.rho != params.rho:
        params = params.replace(rho=circuit.rho)
    return params, circuit


def stored_energy(circuit: Circuit, storage_voltage, theta_e: float):
    """Energy held by the circuit's own capacitor, c_s y_s^2 / (2 theta_e).

    Parameters
    ----------
    circuit : Circuit
        The circuit [ND].
    storage_voltage : float or array_like
        The capacitor's voltage y_s [V].
    theta_e : float
        Electromechanical coupling [ND].

    Returns
    -------
    float or numpy.ndarray
        The stored energy [E] (0 without a storage capacitor).
    """
    if not isinstance(circuit, Storage):
        return 0.0 * np.asarray(storage_voltage, dtype=float)
    ys = np.asarray(storage_voltage, dtype=float)
    return circuit.capacitance_ratio * ys**2 / (2.0 * theta_e)


# --- SI ------------------------------------------------------------------------------------
# Dimensionless voltage y = V / V_ref and time tau = omega_n t, with V_ref = x_ref theta /
# (C_p theta_e) from the harvester's modal model (plectrum.physical.ModalModel.voltage_scale):
#   y_b = V_b / V_ref, y_d = V_d / V_ref, y_s = V_s / V_ref,
#   c_s = C_s / C_p, rho_s = 1 / (R_s C_p omega_n), rho = 1 / (R_load C_p omega_n),
#   q = exp(-pi / (2 Q_L)) for an inversion through an inductor of quality factor Q_L.
SI_FIELDS = {"voltage": "V", "diode_drop": "V", "voltage0": "V", "capacitance_ratio": "F",
             "load": "ohm", "rho": "ohm", "efficiency": "1", "inversion": "Q_L"}


def from_si(name: str, scales: dict, **si) -> Circuit:
    """A circuit from SI values.

    Parameters
    ----------
    name : {"resistor", "battery", "storage", "sece", "sshi"}
        The circuit [ND].
    scales : dict
        ``voltage`` [V per unit y], ``capacitance`` (C_p) [F] and ``omega_n`` [rad/s], from
        `plectrum.physical.circuit_scales`.
    **si
        Its fields in SI: voltages [V], capacitance [F], resistances [ohm] (``math.inf``:
        none), the inversion as the inductor's quality factor Q_L [ND] (``inversion_q`` gives
        q directly).

    Returns
    -------
    Circuit
        The dimensionless circuit [ND].

    Raises
    ------
    ParameterError
        A bad value, quoted in the unit it was given, naming its field.
    """
    if name not in CIRCUITS:
        raise ParameterError("circuit", name, f"must be one of {', '.join(CIRCUITS)}")
    owner = CIRCUITS[name].__name__
    values = {}
    for key, value in si.items():
        if key == "inversion_q":
            values["inversion"] = value
            continue
        unit = SI_FIELDS.get(key)
        if unit is None:
            raise ParameterError(f"{owner}.{key}", value, "is not an SI circuit field")
        if unit == "ohm" and value == math.inf:  # no resistor: rho = 1 / (R C_p omega_n) = 0
            values[key] = 0.0
            continue
        value = _real(owner, key, value)
        if unit == "V":
            values[key] = value / scales["voltage"]
        elif unit == "F":
            values[key] = value / scales["capacitance"]
        elif unit == "ohm":
            if value <= 0.0:
                raise ParameterError(f"{owner}.{key}", value, "must be > 0 ohm")
            values[key] = 1.0 / (value * scales["capacitance"] * scales["omega_n"])
        elif unit == "Q_L":
            if value <= 0.0:
                raise ParameterError(f"{owner}.{key}", value, "(the quality factor) must be > 0")
            values[key] = math.exp(-math.pi / (2.0 * value))
        else:
            values[key] = value
    try:
        return make_circuit(name, **values)
    except ParameterError as exc:  # the value as given, in its SI unit (the scales are > 0)
        field = exc.name.split(".")[-1]
        if field in si and SI_FIELDS.get(field) in ("V", "F"):
            raise ParameterError(exc.name, f"{si[field]} {SI_FIELDS[field]}",
                                 str(exc).split(": ", 1)[-1]) from None
        raise


def to_si(circuit: Circuit, scales: dict) -> dict:
    """The circuit's fields in SI, the inverse of `from_si`.

    Parameters
    ----------
    circuit : Circuit
        The circuit [ND].
    scales : dict
        As for `from_si` [V, F, rad/s].

    Returns
    -------
    dict
        ``circuit`` [ND] and each field with its unit in the key: ``voltage_V`` [V],
        ``capacitance_F`` [F], ``load_ohm`` / ``rho_ohm`` [ohm] (None: no load); ``inversion``
        stays q [ND].
    """
    out = {"circuit": circuit.name}
    for f in fields(circuit):
        value, unit = getattr(circuit, f.name), SI_FIELDS[f.name]
        if unit == "V":
            out[f.name + "_V"] = value * scales["voltage"]
        elif unit == "F":
            out["capacitance_F"] = value * scales["capacitance"]
        elif unit == "ohm":
            key = "load_ohm" if f.name == "load" else "rho_ohm"
            out[key] = None if value == 0.0 else 1.0 / (value * scales["capacitance"]
                                                       * scales["omega_n"])  # None: no load
        else:
            out[f.name] = value
    return out
