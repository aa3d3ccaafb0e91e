"""From the harvester's tables to the model: a stepped bimorph cantilever in SI units.

The beam is a substrate of length L whose clamped end is covered over L_p by two identical
piezoelectric layers (Tables 1 and A1). Covered and bare segments have their own bending
stiffness EI and mass per length m, so the first bending mode is that of a two-segment
clamped-free Euler-Bernoulli beam: the 8x8 characteristic determinant (built with sympy,
solved numerically) gives omega_n and the mode shape phi, normalised to phi(L) = 1 so the
modal coordinate is the tip deflection.

Modal mass M = int m phi^2, stiffness K = omega_n^2 M = int EI phi''^2. Appendix A (eq. A5),
series-connected layers: C_p = eps33 b L_p / (2 h_p), theta = e31 b (h_p + h_s)/2 phi'(L_p)
(the integral of phi'' from the clamp, phi'(0) = 0), with e31 = d31 E_p where a table gives
d31, and the table's permittivity taken as eps33^S.

Dimensionless groups (eqs. 4-5) for a load R_load: eta = 2 zeta, rho = 1/(R_load C_p omega_n),
and, dividing eq. (1) by M so its coupling is theta/M while eq. (2) keeps theta,
theta_e = theta^2 / (M C_p omega_n^2). Eq. (5) prints theta_e = 2 theta^2/(C_p omega_n^2): the
factor 2 (and the missing M) are examined in the report. Scales: T = 1/omega_n, a length W
(free for gamma = 0; chosen in config), V = omega_n^2 W M / theta, and a contact stiffness
k_c = kappa K for the tip force.
"""

from __future__ import annotations

import math
import os
from dataclasses import asdict, dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from .parameters import ParameterError, Parameters, baseline

__all__ = ["BUILTIN", "DEFAULT_LENGTH_SCALE", "Device", "EPS0", "HARVESTER_DIR",
           "HARVESTER_KEYS", "Harvester", "HarvesterFileError", "LAYER_FIELDS", "LIMIT_KEYS",
           "Layer", "Limits", "ModalModel", "ModeShape", "PIEZO_COUPLING", "PIEZO_PERMITTIVITY",
           "ROTOR_KEYS", "Rotor", "Scales", "SteppedBeam", "TABLES", "TABLE_1", "TABLE_A1",
           "UNIFORM_ROOT", "check_keys", "clamp_strain_per_tip", "dimensionless", "harvester",
           "hermite_fe_frequency", "load_device", "load_for_rho", "load_harvester",
           "modal_model", "mode_shape", "natural_frequency", "parameter_report",
           "periodic_summary_si", "positive_field", "read_yaml", "si_model", "single_summary_si",
           "stepped_beam"]

UNIFORM_ROOT = 1.8751040687119611  # beta L of a uniform clamped-free beam, first mode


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
    """

    name: str
    substrate: Layer
    piezo: Layer
    e31: float  # C/m^2 (magnitude is what enters theta^2)
    eps33: float  # F/m
    source: str = ""
    damping_ratio: float = 0.0073  # zeta of the first mode (eta = 2 zeta)

    def __post_init__(self):
        for part in ("substrate", "piezo"):
            for key, value in asdict(getattr(self, part)).items():
                if not (math.isfinite(value) and value > 0):
                    raise ParameterError(f"{part}.{key}", value, "must be finite and > 0")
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

    @property
    def bare(self) -> tuple[float, float]:
        """(EI [N m^2], m [kg/m]) of the substrate alone, beyond the piezo layers."""
        s = self.substrate
        return (s.youngs_modulus * s.width * s.thickness**3 / 12.0,
                s.density * s.width * s.thickness)


# --- harvester files (config/harvesters, shipped in plectrum/harvesters) -----------------

EPS0 = 8.8541878128e-12  # F/m
HARVESTER_DIR = Path(__file__).parent / "harvesters"
BUILTIN = {"1": "table_1.yaml", "A1": "table_A1.yaml", "pzt5h": "pzt5h_bimorph.yaml"}

# field -> (what it is, unit factor to SI); every layer needs all of them
LAYER_FIELDS = {
    "length_mm": ("length from the clamp", 1e-3),
    "width_mm": ("width", 1e-3),
    "thickness_mm": ("thickness (one layer)", 1e-3),
    "density_kg_m3": ("density", 1.0),
    "youngs_modulus_gpa": ("Young's modulus", 1e9),
}
PIEZO_COUPLING = {"e31_c_m2": ("|e31|", 1.0), "d31_pm_v": ("|d31| (e31 = d31 E_p)", 1e-12)}
PIEZO_PERMITTIVITY = {
    "eps33_nf_m": ("the beam's permittivity eps33 (plane stress, eps33_bar)", 1e-9),
    "eps33t_relative": ("K33^T, the free relative permittivity (eps33_bar = K33^T eps0 - "
                        "e31^2 / E_p)", EPS0),
}
HARVESTER_KEYS = ("name", "source", "layers", "substrate", "piezo", "damping_ratio", "rotor",
                  "load_kohm", "limits")

# The physical range of each number of a harvester or device file, in the unit its key
# states: wide enough for any real bimorph and rotor (a 10 um MEMS beam to a 10 m blade, soft
# polymers of 0.1 MPa to diamond, PVDF's e31 of 0.03 C/m^2 to single crystals' 30), narrow
# enough that a typo (a modulus in Pa where GPa is asked, 1e300) is refused by its key
# instead of being simulated. Every key of the schema that holds a number has one.
FIELD_RANGES = {
    "length_mm": (1e-2, 1e4), "width_mm": (1e-2, 1e4), "thickness_mm": (1e-4, 1e3),
    "density_kg_m3": (10.0, 3e4), "youngs_modulus_gpa": (1e-4, 2e3),
    "e31_c_m2": (1e-5, 100.0), "d31_pm_v": (1e-3, 1e4),
    "eps33_nf_m": (1e-3, 1e4), "eps33t_relative": (1.0, 1e5),
    "radius_mm": (1e-2, 1e5), "kappa": (1e-6, 1e9), "contact_stiffness_n_m": (1e-6, 1e12),
    "rpm": (1e-3, 1e6), "load_kohm": (1e-6, 1e9),
    "max_contact_force_n": (1e-9, 1e6), "max_tip_displacement_mm": (1e-6, 1e4),
    "max_strain": (1e-9, 1.0),
}


class HarvesterFileError(ParameterError):
    """A harvester or device file has a missing, unknown or invalid field (``name``: the file
    and the field's dotted path)."""


def positive_field(where: str, key: str, value, allow_none: bool = False):
    """A finite number > 0 (or None if allowed), else HarvesterFileError naming ``where.key``.

    Parameters
    ----------
    where : str
        The file and the dotted path of the field's mapping, for the error [ND].
    key : str
        The field's name [ND].
    value : object
        The value read from the file [ND], in the field's unit (e.g. mm, GPa).
    allow_none : bool, default False
        Whether None (YAML null) is accepted [ND].

    Returns
    -------
    float or None
        The value as a float, in the field's unit as given [ND]; None if allowed and given.

    Raises
    ------
    HarvesterFileError
        Not a number (a bool neither), not finite, not > 0, or outside the key's physical
        range (`FIELD_RANGES`).
    """
    if value is None and allow_none:
        return None
    if isinstance(value, bool) or not isinstance(value, int | float):
        hint = ""
        if isinstance(value, str):
            try:
                float(value)
                hint = (" (YAML reads an exponent without its sign as text: write 1.0e+3, "
                        "not 1.0e3)")
            except ValueError:
                pass
        raise HarvesterFileError(f"{where}.{key}", value, "must be a number" + hint)
    if not (math.isfinite(value) and value > 0):
        raise HarvesterFileError(f"{where}.{key}", value, "must be finite and > 0")
    lo, hi = FIELD_RANGES.get(key, (0.0, math.inf))
    if not lo <= value <= hi:
        raise HarvesterFileError(f"{where}.{key}", value, f"is outside the physical range "
                                 f"{lo:g} ... {hi:g} (in the unit the key names)")
    return float(value)


def check_keys(where: str, data, allowed, required=()) -> dict:
    """``data`` is a mapping whose keys are all in ``allowed`` and include ``required``.

    Parameters
    ----------
    where : str
        The file and the dotted path of ``data``, for the error [ND].
    data : object
        The mapping read from the file [ND].
    allowed : sequence of str
        The keys it may have [ND].
    required : sequence of str, default ()
        The keys it must have [ND].

    Returns
    -------
    dict
        ``data`` itself [ND].

    Raises
    ------
    HarvesterFileError
        Not a mapping, an unknown key (the error lists the known ones) or a missing one.
    """
    if not isinstance(data, dict):
        raise HarvesterFileError(where, data, "must be a mapping of fields")
    for key in data:
        if key not in allowed:
            raise HarvesterFileError(f"{where}.{key}", data[key], "is not a field here (known: "
                                     f"{', '.join(allowed)})")
    for key in required:
        if key not in data:
            raise HarvesterFileError(f"{where}.{key}", None, "is required")
    return data


def _layer(where: str, data: dict) -> Layer:
    return Layer(*(positive_field(where, k, data[k]) * unit
                   for k, (_, unit) in LAYER_FIELDS.items()))


def _one_of(where: str, data: dict, options: dict) -> tuple[str, float]:
    given = [k for k in options if k in data]
    if len(given) != 1:
        raise HarvesterFileError(f"{where}.{'|'.join(options)}", given or None,
                                 "give exactly one of them")
    key = given[0]
    return key, positive_field(where, key, data[key]) * options[key][1]


def read_yaml(source) -> tuple[dict, str]:
    """(mapping, label) of a YAML file path, a built-in name (``BUILTIN``) or a mapping.

    Parameters
    ----------
    source : str, os.PathLike or dict
        A path, a built-in name (1, A1, pzt5h: `HARVESTER_DIR`) or an already parsed
        mapping [ND].

    Returns
    -------
    data : object
        The parsed YAML [ND] (a mapping for a valid file; not checked here), or ``source``
        itself if it is a dict.
    label : str
        The file's name, or ``"harvester"`` for a mapping [ND].

    Raises
    ------
    HarvesterFileError
        The file cannot be read or is not valid YAML.
    """
    import yaml

    if isinstance(source, dict):
        return source, "harvester"
    if not isinstance(source, str | os.PathLike):
        raise HarvesterFileError("harvester", type(source).__name__, "must be a file's path, "
                                 f"a built-in name ({', '.join(BUILTIN)}) or a mapping")
    name = str(source)
    path = HARVESTER_DIR / BUILTIN[name] if name in BUILTIN else Path(name)
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as exc:
        why = exc.strerror if isinstance(exc, OSError) and exc.strerror else exc
        raise HarvesterFileError("harvester", name, f"cannot be read ({why})") from None
    try:
        data = yaml.load(text, Loader=_unique_key_loader())  # noqa: S506 - a SafeLoader
    except _DuplicateKey as exc:
        raise HarvesterFileError(f"{path.name}.{exc.key}", exc.value, f"is given twice (line "
                                 f"{exc.line}); each key once") from None
    except yaml.YAMLError as exc:
        raise HarvesterFileError(path.name, name, f"is not valid YAML ({exc})") from None
    if not isinstance(data, dict):
        what = "nothing (the file is empty)" if data is None else \
            f"a YAML {type(data).__name__} ({_short(data)})"
        raise HarvesterFileError(path.name, name, f"holds {what}; expected a mapping of "
                                 "fields (name, layers, substrate, piezo, damping_ratio, ...: "
                                 "config/harvesters/ has examples)")
    return data, path.name


class _DuplicateKey(Exception):
    def __init__(self, key, value, line):
        self.key, self.value, self.line = key, value, line


def _short(value) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _unique_key_loader():
    """yaml's SafeLoader, except that a mapping with a key given twice is refused (yaml keeps
    the last value silently)."""
    import yaml

    class UniqueKeyLoader(yaml.SafeLoader):
        pass

    def mapping(loader, node):
        seen = set()
        for key_node, value_node in node.value:
            key = loader.construct_object(key_node, deep=True)
            if key in seen:
                raise _DuplicateKey(key, _short(loader.construct_object(value_node, deep=True)),
                                    key_node.start_mark.line + 1)
            seen.add(key)
        return loader.construct_mapping(node, deep=True)

    UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, mapping)
    return UniqueKeyLoader


def load_harvester(source, label: str | None = None) -> Harvester:
    """The Harvester of a harvester file (a path, a built-in name: 1, A1, pzt5h, or the parsed
    mapping, named ``label`` in errors), validated field by field: an error names the file and
    the field.

    The file: ``name``, ``layers: 2``, ``substrate`` and ``piezo`` with `LAYER_FIELDS` (mm,
    kg/m^3, GPa), the piezo's coupling (one of `PIEZO_COUPLING`: e31_c_m2 or d31_pm_v, e31 =
    d31 E_p) and permittivity (one of `PIEZO_PERMITTIVITY`: eps33_nf_m or eps33t_relative),
    ``damping_ratio`` in [0, 1), optional ``source``; a device file's ``rotor``,
    ``load_kohm`` and ``limits`` are allowed and ignored here.

    Parameters
    ----------
    source : str, os.PathLike or dict
        The file, as for `read_yaml` [ND].
    label : str, optional
        The name errors give it [ND]; default the file's name.

    Returns
    -------
    Harvester
        The harvester, in SI units [ND].

    Raises
    ------
    HarvesterFileError
        A missing, unknown or invalid field (the file and the field's dotted path).
    ParameterError
        A piezo layer longer than the substrate (``piezo.length``, from `Harvester`).
    """
    data, name = read_yaml(source)
    label = label or name
    check_keys(label, data, HARVESTER_KEYS, ("name", "layers", "substrate", "piezo",
                                             "damping_ratio"))
    for key in ("name", "source"):
        if key in data and not isinstance(data[key], str | int | float) or \
                isinstance(data.get(key), bool):
            raise HarvesterFileError(f"{label}.{key}", data[key], "must be a text")
    if data["layers"] != 2 or isinstance(data["layers"], bool):
        raise HarvesterFileError(f"{label}.layers", data["layers"], "must be 2: plectrum "
                                 "models bimorphs (two identical series-connected layers)")
    sub = check_keys(f"{label}.substrate", data["substrate"], tuple(LAYER_FIELDS),
                     tuple(LAYER_FIELDS))
    pz = check_keys(f"{label}.piezo", data["piezo"],
                    (*LAYER_FIELDS, *PIEZO_COUPLING, *PIEZO_PERMITTIVITY), tuple(LAYER_FIELDS))
    substrate, piezo = _layer(f"{label}.substrate", sub), _layer(f"{label}.piezo", pz)
    key, coupling = _one_of(f"{label}.piezo", pz, PIEZO_COUPLING)
    e31 = coupling * piezo.youngs_modulus if key == "d31_pm_v" else coupling
    key, eps = _one_of(f"{label}.piezo", pz, PIEZO_PERMITTIVITY)
    if key == "eps33t_relative":
        eps -= e31**2 / piezo.youngs_modulus
        if eps <= 0:
            raise HarvesterFileError(f"{label}.piezo.eps33t_relative", pz[key],
                                     "leaves eps33_bar <= 0 with this d31 and E_p")
    zeta = data["damping_ratio"]
    if isinstance(zeta, bool) or not isinstance(zeta, int | float) or not 0 <= zeta < 1:
        raise HarvesterFileError(f"{label}.damping_ratio", zeta, "must be a number in [0, 1)")
    return Harvester(str(data["name"]), substrate, piezo, e31, eps, str(data.get("source", "")),
                     float(zeta))


# --- device files: the harvester with its rotor, load and limits ---------------------

ROTOR_KEYS = ("radius_mm", "kappa", "contact_stiffness_n_m", "plectra", "rpm")
LIMIT_KEYS = ("max_contact_force_n", "max_tip_displacement_mm", "max_strain")
@dataclass(frozen=True)
class Rotor:
    """The plectrum's rotor of a device file (`load_device`; exactly one of ``kappa`` and
    ``contact_stiffness_n_m`` is given there).

    Attributes
    ----------
    radius_mm : float
        Radius of the plectrum's circle [mm].
    kappa : float or None, default None
        Contact stiffness over the beam's modal stiffness [ND].
    contact_stiffness_n_m : float or None, default None
        Contact stiffness [N/m].
    plectra : int, default 1
        Plectra evenly spaced on the rotor [ND].
    rpm : tuple of float, default (100, 4500)
        (min, max) rotation speed of the design range [rpm].
    """

    radius_mm: float
    kappa: float | None = None  # contact stiffness / modal stiffness
    contact_stiffness_n_m: float | None = None
    plectra: int = 1
    rpm: tuple[float, float] = (100.0, 4500.0)


@dataclass(frozen=True)
class Limits:
    """A device's design limits (None: no limit).

    Attributes
    ----------
    max_contact_force_n : float or None, default None
        Largest allowed contact force [N].
    max_tip_displacement_mm : float or None, default None
        Largest allowed tip displacement [mm].
    max_strain : float or None, default None
        Largest allowed surface strain of the piezo layers at the clamp [ND].
    """

    max_contact_force_n: float | None = None
    max_tip_displacement_mm: float | None = None
    max_strain: float | None = None


@dataclass(frozen=True)
class Device:
    """A harvester with its rotor, load and limits (SI), as `load_device` reads it.

    Attributes
    ----------
    harvester : Harvester
        The beam [ND].
    rotor : Rotor
        The plectrum's rotor [ND].
    load_kohm : float or None
        The load resistance [kΩ]; None: the load that gives the paper's rho.
    limits : Limits
        The design limits [ND].
    label : str, default ""
        The file's name [ND].
    """

    harvester: Harvester
    rotor: Rotor
    load_kohm: float | None
    limits: Limits
    label: str = ""

    @property
    def volume_cm3(self) -> float:
        """The beam's volume: substrate plus both piezoelectric layers [cm^3]."""
        s, p = self.harvester.substrate, self.harvester.piezo
        return (s.length * s.width * s.thickness + 2 * p.length * p.width * p.thickness) * 1e6

    def kappa(self) -> float:
        """The contact stiffness over the modal stiffness [ND]: the rotor's kappa, or its
        contact_stiffness_n_m over `modal_model`'s stiffness."""
        if self.rotor.kappa is not None:
            return self.rotor.kappa
        return self.rotor.contact_stiffness_n_m / modal_model(
            self.harvester).modal_stiffness_n_per_m


def _rotor(label: str, data) -> Rotor:
    where = f"{label}.rotor"
    check_keys(where, data, ROTOR_KEYS, ("radius_mm", "rpm"))
    given = [k for k in ("kappa", "contact_stiffness_n_m") if data.get(k) is not None]
    if len(given) != 1:
        raise HarvesterFileError(f"{where}.kappa|contact_stiffness_n_m", given or None,
                                 "give exactly one of them")
    plectra = data.get("plectra", 1)
    if isinstance(plectra, bool) or not isinstance(plectra, int) or plectra < 1:
        raise HarvesterFileError(f"{where}.plectra", plectra, "must be an integer >= 1")
    rpm = data["rpm"]
    if not (isinstance(rpm, list | tuple) and len(rpm) == 2):
        raise HarvesterFileError(f"{where}.rpm", rpm, "must be [min, max]")
    lo, hi = (positive_field(where, "rpm", v) for v in rpm)
    if not lo < hi:
        raise HarvesterFileError(f"{where}.rpm", rpm, "needs min < max")
    return Rotor(positive_field(where, "radius_mm", data["radius_mm"]),
                 positive_field(where, "kappa", data.get("kappa"), True),
                 positive_field(where, "contact_stiffness_n_m",
                                data.get("contact_stiffness_n_m"), True), plectra, (lo, hi))


def load_device(source) -> Device:
    """The Device of a device file (path, built-in name or mapping): a harvester file with the
    optional ``rotor`` (radius_mm, kappa or contact_stiffness_n_m, plectra, rpm: [min, max]),
    ``load_kohm`` and ``limits`` (max_contact_force_n, max_tip_displacement_mm, max_strain;
    null: none), each field validated and named in errors.
    A missing ``rotor`` is the paper's (R = 30 mm, kappa = 316.23, one plectrum).

    Parameters
    ----------
    source : str, os.PathLike or dict
        The device file, as for `read_yaml` [ND].

    Returns
    -------
    Device
        The device [ND]: its fields in SI or in the units their names state (mm, kΩ, N).

    Raises
    ------
    HarvesterFileError
        A missing, unknown or invalid field, naming the file and the field (also: ``rotor``
        without exactly one of kappa and contact_stiffness_n_m, plectra not an integer >= 1,
        rpm not [min, max] with 0 < min < max).
    """
    data, label = read_yaml(source)
    h = load_harvester(data, label)  # the harvester part, with the same field-named errors
    rotor = _rotor(label, data["rotor"]) if data.get("rotor") is not None else Rotor(
        30.0, kappa=baseline().kappa)
    limits = data.get("limits")
    limits = {} if limits is None else limits  # absent or null: no limits; [] or 0 refused
    check_keys(f"{label}.limits", limits, LIMIT_KEYS)
    lim = Limits(*(positive_field(f"{label}.limits", k, limits.get(k), True)
                   for k in LIMIT_KEYS))
    load = positive_field(label, "load_kohm", data.get("load_kohm"), True)
    return Device(h, rotor, load, lim, label)


TABLE_1 = load_harvester("1")
TABLE_A1 = load_harvester("A1")
TABLES = {"1": TABLE_1, "A1": TABLE_A1}


def harvester(table) -> Harvester:
    """A paper table (1 or A1), a Harvester, or a harvester file (path or built-in name).

    Parameters
    ----------
    table : str, os.PathLike or Harvester
        "1" or "A1" (`TABLES`, loaded once), a Harvester (returned as it is), a built-in
        name (`BUILTIN`) or a path ending in .yaml or .yml [ND].

    Returns
    -------
    Harvester
        The harvester [ND].

    Raises
    ------
    ParameterError
        Anything else (``table``); a file's own errors as for `load_harvester`.
    """
    if isinstance(table, Harvester):
        return table
    if str(table) in TABLES:
        return TABLES[str(table)]
    if str(table) in BUILTIN or str(table).endswith((".yaml", ".yml")):
        return load_harvester(table)
    raise ParameterError("table", table, f"must be one of {', '.join(TABLES)} or a harvester "
                         "file (.yaml)")


# --- the characteristic determinant -------------------------------------------------------


@lru_cache(maxsize=1)
def _determinant_matrix():
    """The 8x8 matrix of the two-segment clamped-free beam, built symbolically once.

    Unknowns: (A, B, C, D) of phi_i = A cos(b_i s) + B sin(b_i s) + C cosh(b_i s) + D sinh(b_i s)
    on each segment (local coordinate s from the segment's left end). Rows: clamp (phi, phi'),
    continuity at the step (phi, phi', EI phi'', EI phi'''), free end (phi'', phi''').
    Rows are divided by powers of b1 so the entries stay O(1). Returns a numpy function
    M(b1, b2, L1, L2, EI2/EI1).
    """
    import sympy as sp

    b1, b2, L1, L2, ei_ratio = sp.symbols("b1 b2 L1 L2 ei_ratio", positive=True)
    s = sp.symbols("s")

    def basis(b):
        return [sp.cos(b * s), sp.sin(b * s), sp.cosh(b * s), sp.sinh(b * s)]

    f1, f2 = basis(b1), basis(b2)

    def d(fs, n, at, b):
        return [sp.diff(f, s, n).subs(s, at) / b**n for f in fs]

    zero4 = [0, 0, 0, 0]
    # continuity rows scaled by b1^n on the left, the right side by b1^n too:
    # phi2^(n)(0) / b1^n = (b2/b1)^n * [phi2^(n)(0)/b2^n]
    q = b2 / b1
    rows = [
        d(f1, 0, 0, b1) + zero4,
        d(f1, 1, 0, b1) + zero4,
        d(f1, 0, L1, b1) + [-x for x in d(f2, 0, 0, b2)],
        d(f1, 1, L1, b1) + [-q * x for x in d(f2, 1, 0, b2)],
        d(f1, 2, L1, b1) + [-ei_ratio * q**2 * x for x in d(f2, 2, 0, b2)],
        d(f1, 3, L1, b1) + [-ei_ratio * q**3 * x for x in d(f2, 3, 0, b2)],
        zero4 + d(f2, 2, L2, b2),
        zero4 + d(f2, 3, L2, b2),
    ]
    matrix = sp.Matrix(rows)
    return sp.lambdify((b1, b2, L1, L2, ei_ratio), matrix, "numpy")


@dataclass(frozen=True)
class SteppedBeam:
    """Two-segment clamped-free beam: (EI, m, length) of the root and tip segments.

    Attributes
    ----------
    ei1, ei2 : float
        Bending stiffness EI of the root (covered) and tip (bare) segment [N m^2].
    m1, m2 : float
        Mass per length of each [kg/m].
    L1, L2 : float
        Length of each [m].
    """

    ei1: float
    m1: float
    L1: float
    ei2: float
    m2: float
    L2: float

    def wavenumbers(self, omega):
        """(b1, b2) = (m_i omega^2 / EI_i)^(1/4) of the two segments at ``omega`` [rad/s],
        in [1/m]."""
        return ((self.m1 * omega**2 / self.ei1) ** 0.25, (self.m2 * omega**2 / self.ei2) ** 0.25)

    def matrix(self, omega: float) -> np.ndarray:
        """The 8x8 characteristic matrix at ``omega`` [rad/s] (rows scaled to O(1))."""
        b1, b2 = self.wavenumbers(omega)
        return np.array(_determinant_matrix()(b1, b2, self.L1, self.L2, self.ei2 / self.ei1),
                        dtype=float)

    def det(self, omega: float) -> float:
        """Its determinant at ``omega`` [rad/s]: zero at a natural frequency."""
        return float(np.linalg.det(self.matrix(omega)))

    def natural_frequency(self) -> float:
        """First root omega_n [rad/s] of the characteristic determinant."""
        L = self.L1 + self.L2
        guesses = [UNIFORM_ROOT**2 * math.sqrt(ei / (m * L**4))
                   for ei, m in ((self.ei1, self.m1), (self.ei2, self.m2))]
        grid = np.geomspace(0.2 * min(guesses), 3.0 * max(guesses), 400)
        vals = np.array([self.det(w) for w in grid])
        idx = np.flatnonzero(np.sign(vals[:-1]) != np.sign(vals[1:]))
        if idx.size == 0:
            raise RuntimeError("no root of the characteristic determinant found")
        i = idx[0]
        return brentq(self.det, grid[i], grid[i + 1], xtol=1e-14, rtol=1e-15)


def stepped_beam(h: Harvester) -> SteppedBeam:
    """The harvester as a two-segment beam: the covered root over the piezo length, the bare
    substrate beyond.

    Parameters
    ----------
    h : Harvester
        The harvester [ND].

    Returns
    -------
    SteppedBeam
        Its segments [ND], fields in SI.
    """
    (ei1, m1), (ei2, m2) = h.covered, h.bare
    return SteppedBeam(ei1, m1, h.piezo.length, ei2, m2, h.substrate.length - h.piezo.length)


@lru_cache(maxsize=64)  # a determinant root search (~0.4 s); Harvester is frozen, hashable
def natural_frequency(h: Harvester) -> float:
    """First bending natural frequency omega_n [rad/s] from the characteristic determinant.

    Cached per harvester (a root search of ~0.4 s).

    Parameters
    ----------
    h : Harvester
        The harvester [ND].

    Returns
    -------
    float
        omega_n [rad/s].

    Raises
    ------
    RuntimeError
        No sign change of the determinant in its scan (from 0.2 times the smaller to 3
        times the larger estimate of a uniform beam of either segment's section).
    """
    return stepped_beam(h).natural_frequency()


@dataclass(frozen=True)
class ModeShape:
    """phi on the two segments (normalised phi(L) = 1), with derivatives.

    On segment i, phi = A cos(b_i s) + B sin(b_i s) + C cosh(b_i s) + D sinh(b_i s), s from
    the segment's left end. Call it at x [m] from the clamp for phi [ND];
    ``derivative(x, n)`` (n = 0 … 3) gives the n-th derivative [1/m^n].

    Attributes
    ----------
    h : Harvester
        The harvester [ND].
    omega : float
        The mode's natural frequency [rad/s].
    coeffs : numpy.ndarray
        The 8 coefficients (A, B, C, D) of segment 1, then segment 2 [ND] (`mode_shape`
        scales them so that phi(L) = 1).
    """

    h: Harvester
    omega: float
    coeffs: np.ndarray  # 8 coefficients (segment 1, segment 2)

    def _eval(self, x, n):
        x = np.atleast_1d(np.asarray(x, dtype=float))
        beam = stepped_beam(self.h)
        b1, b2 = beam.wavenumbers(self.omega)
        L1 = beam.L1
        out = np.empty_like(x)
        for seg, (b, s, c) in enumerate(((b1, x, self.coeffs[:4]), (b2, x - L1,
                                                                     self.coeffs[4:]))):
            z = b * s
            funcs = [
                (np.cos(z), np.sin(z), np.cosh(z), np.sinh(z)),
                (-np.sin(z), np.cos(z), np.sinh(z), np.cosh(z)),
                (-np.cos(z), -np.sin(z), np.cosh(z), np.sinh(z)),
                (np.sin(z), -np.cos(z), np.sinh(z), np.cosh(z)),
            ][n]
            val = b**n * sum(ci * fi for ci, fi in zip(c, funcs, strict=True))
            mask = x <= L1 if seg == 0 else x > L1
            out[mask] = val[mask]
        return out

    def __call__(self, x):
        return self._eval(x, 0)

    def derivative(self, x, n=1):
        return self._eval(x, n)


def mode_shape(h: Harvester, omega: float | None = None) -> ModeShape:
    """The mode shape at ``omega``: the null vector of the characteristic matrix (its
    smallest singular value's), normalised to phi(L) = 1 at the tip.

    Parameters
    ----------
    h : Harvester
        The harvester [ND].
    omega : float, optional
        The frequency [rad/s]; default `natural_frequency` (the first mode).

    Returns
    -------
    ModeShape
        phi(x) [ND] of x [m], with its derivatives.
    """
    omega = natural_frequency(h) if omega is None else omega
    # the null vector of the matrix (right singular vector of the smallest singular value)
    _, _, vh = np.linalg.svd(stepped_beam(h).matrix(omega))
    coeffs = vh[-1]
    shape = ModeShape(h, omega, coeffs)
    tip = shape(h.substrate.length)[0]
    return ModeShape(h, omega, coeffs / tip)


@dataclass(frozen=True)
class ModalModel:
    """Single-mode model of eqs. (1)-(2), SI units, referred to the tip deflection.

    Attributes
    ----------
    harvester : str
        The harvester's name [ND].
    natural_frequency_hz : float
        f_n = omega_n / (2 pi) [Hz].
    omega_n : float
        First natural frequency [rad/s].
    modal_mass_kg : float
        M = int m phi^2 [kg].
    modal_stiffness_n_per_m : float
        K = omega_n^2 M [N/m].
    stiffness_from_curvature_n_per_m : float
        int EI phi''^2 [N/m], a check: equals K up to quadrature error.
    capacitance_f : float
        C_p = eps33 b L_p / (2 h_p) of the series-connected layers [F].
    coupling_n_per_v : float
        theta of eq. (A5) [N/V] (= C/m).
    """

    harvester: str
    natural_frequency_hz: float
    omega_n: float  # rad/s
    modal_mass_kg: float
    modal_stiffness_n_per_m: float
    stiffness_from_curvature_n_per_m: float  # int EI phi''^2: equals the above (check)
    capacitance_f: float
    coupling_n_per_v: float  # theta of eq. (A5), C/m = N/V

    def as_dict(self):
        """The fields as a dict, each in the unit its name states."""
        return asdict(self)


@lru_cache(maxsize=64)  # ~0.8 s per harvester; every SI conversion asks for it again
def modal_model(h: Harvester, n_quad: int = 4001) -> ModalModel:
    """The single-mode model of a harvester: omega_n, the mode shape, and the modal mass,
    stiffness, capacitance and coupling of Appendix A (see the module docstring).

    Cached per (harvester, n_quad).

    Parameters
    ----------
    h : Harvester
        The harvester [ND].
    n_quad : int, default 4001
        Trapezoid points per segment of the modal integrals [ND].

    Returns
    -------
    ModalModel
        The model [ND], fields in SI (kg, N/m, F, N/V, rad/s, Hz).
    """
    omega = natural_frequency(h)
    phi = mode_shape(h, omega)
    (ei1, m1), (ei2, m2) = h.covered, h.bare
    L, Lp = h.substrate.length, h.piezo.length
    x1 = np.linspace(0.0, Lp, n_quad)
    x2 = np.linspace(Lp, L, n_quad)[1:]
    x2 = np.concatenate([[Lp * (1 + 1e-15)], x2])

    def integ(x, y):
        return float(np.trapezoid(y, x))

    mass = m1 * integ(x1, phi(x1) ** 2) + m2 * integ(x2, phi(x2) ** 2)
    curv = (ei1 * integ(x1, phi.derivative(x1, 2) ** 2)
            + ei2 * integ(x2, phi.derivative(x2, 2) ** 2))
    p, s = h.piezo, h.substrate
    cp = h.eps33 * p.width * p.length / (2.0 * p.thickness)
    theta = float(h.e31 * p.width * 0.5 * (p.thickness + s.thickness) * abs(
        phi.derivative(Lp, 1)[0]))
    return ModalModel(h.name, omega / (2 * math.pi), omega, mass, omega**2 * mass, curv, cp,
                      theta)


def hermite_fe_frequency(h: Harvester, n_elements: int = 80) -> float:
    """Independent cross-check: first natural frequency [rad/s] by Hermite cubic beam FE.

    Parameters
    ----------
    h : Harvester
        The harvester [ND].
    n_elements : int, default 80
        Elements over the beam [ND], shared between the segments by length (at least 2 on
        the covered one).

    Returns
    -------
    float
        The lowest eigenfrequency of the clamped FE model [rad/s].
    """
    L, Lp = h.substrate.length, h.piezo.length
    n1 = max(2, round(n_elements * Lp / L))
    nodes = np.concatenate([np.linspace(0.0, Lp, n1 + 1), np.linspace(Lp, L,
                                                                        n_elements - n1 + 1)[1:]])
    ndof = 2 * len(nodes)
    K = np.zeros((ndof, ndof))
    M = np.zeros((ndof, ndof))
    for e in range(len(nodes) - 1):
        le = nodes[e + 1] - nodes[e]
        mid = 0.5 * (nodes[e] + nodes[e + 1])
        ei, m = h.covered if mid < Lp else h.bare
        k = ei / le**3 * np.array([[12, 6 * le, -12, 6 * le],
                                   [6 * le, 4 * le**2, -6 * le, 2 * le**2],
                                   [-12, -6 * le, 12, -6 * le],
                                   [6 * le, 2 * le**2, -6 * le, 4 * le**2]])
        mm = m * le / 420 * np.array([[156, 22 * le, 54, -13 * le],
                                      [22 * le, 4 * le**2, 13 * le, -3 * le**2],
                                      [54, 13 * le, 156, -22 * le],
                                      [-13 * le, -3 * le**2, -22 * le, 4 * le**2]])
        idx = slice(2 * e, 2 * e + 4)
        K[idx, idx] += k
        M[idx, idx] += mm
    from scipy.linalg import eigh

    free = slice(2, ndof)  # clamp: w = w' = 0 at the root
    vals = eigh(K[free, free], M[free, free], eigvals_only=True, subset_by_index=(0, 0))
    return math.sqrt(vals[0])


def clamp_strain_per_tip(h: Harvester, shape: str = "mode") -> float:
    """Peak surface strain of the piezoelectric layers at the clamp per metre of tip deflection
    [1/m]: the outer surface's distance from the (symmetric) neutral axis, h_s/2 + h_p, times
    the curvature at the clamp per tip deflection.

    ``shape="mode"``: the first mode's curvature |phi''(0)| with phi(L) = 1 (the single-mode
    model's own shape; (beta L)^2 / L^2 = 3.516 / L^2 for a uniform beam). ``shape="static"``:
    the static shape under a tip load, L / (EI_1 int_0^L (L - x)^2 / EI(x) dx) (3 / L^2 for a
    uniform beam, so the strain is 3 h delta / (2 L^2) with h the total thickness).

    Parameters
    ----------
    h : Harvester
        The harvester [ND].
    shape : {"mode", "static"}
        The deflected shape [ND].

    Returns
    -------
    float
        Clamp strain per tip deflection [1/m].

    Raises
    ------
    ParameterError
        Any other ``shape``.
    """
    c = 0.5 * h.substrate.thickness + h.piezo.thickness
    if shape == "mode":
        return c * abs(float(mode_shape(h).derivative(0.0, 2)[0]))
    if shape == "static":
        (ei1, _), (ei2, _) = h.covered, h.bare
        L, Lp = h.substrate.length, h.piezo.length
        compliance = (L**3 - (L - Lp) ** 3) / (3.0 * ei1) + (L - Lp) ** 3 / (3.0 * ei2)
        return c * (L / ei1) / compliance
    raise ParameterError("shape", shape, "must be 'mode' or 'static'")


# --- dimensionless groups ----------------------------------------------------------------


@dataclass(frozen=True)
class Scales:
    """SI scales of the dimensionless model: t~ = T t, w~ = W x, V~ = V y.

    Attributes
    ----------
    T : float
        Time scale 1 / omega_n [s].
    W : float
        Length scale of the tip displacement [m].
    V : float
        Voltage scale omega_n^2 W M / theta [V].
    load_ohm : float
        The load resistance [Ω].
    modal : ModalModel
        The harvester's single-mode model [ND].
    """

    T: float  # s
    W: float  # m
    V: float  # V
    load_ohm: float
    modal: ModalModel

    def time(self, t):
        """Time [s] of dimensionless time t [T]."""
        return np.asarray(t) * self.T

    def displacement(self, x):
        """Tip displacement [m] of dimensionless x [W]."""
        return np.asarray(x) * self.W

    def voltage(self, y):
        """Piezo voltage [V] of dimensionless y (in units of the voltage scale)."""
        return np.asarray(y) * self.V

    def power(self, y):
        """Load power V~^2 / R_load [W] of dimensionless y."""
        return (np.asarray(y) * self.V) ** 2 / self.load_ohm

    def energy(self, q_dimensionless, rho, theta_e):
        """Harvested energy [J] from the dimensionless load energy Q = int (rho/theta_e) y^2."""
        return self.V**2 * self.T / self.load_ohm * theta_e / rho * q_dimensionless


def dimensionless(h: Harvester, load_ohm: float, zeta: float, length_scale: float,
                  kappa: float, R: float, omega: float, w_d: float, phi0: float = 0.0,
                  beta: float = 0.0, factor_two: bool = False) -> tuple[Parameters, Scales]:
    """Parameters of eqs. (6)-(9) for harvester ``h`` with a load and a plectrum.

    ``R`` and ``w_d`` are dimensionless (in units of ``length_scale``), ``omega`` is the
    dimensionless plectrum frequency Omega/omega_n, ``kappa`` the contact stiffness over the
    modal stiffness. ``factor_two`` applies eq. (5)'s printed factor 2 to theta_e.

    Parameters
    ----------
    h : Harvester
        The harvester [ND].
    load_ohm : float
        The load resistance [Ω] (> 0): rho = 1 / (R_load C_p omega_n).
    zeta : float
        The damping ratio [ND] (>= 0): eta = 2 zeta.
    length_scale : float
        The length scale W [m] (> 0).
    kappa : float
        Contact stiffness over the modal stiffness [ND].
    R : float
        The plectrum's radius [W].
    omega : float
        The plectrum's rotation rate Omega / omega_n [1/T].
    w_d : float
        The overlap [W].
    phi0 : float, default 0
        The plectrum's phase at t = 0 [rad].
    beta : float, default 0
        Cubic stiffness per modal mass, the SI coefficient of x~^3 in the modal equation
        [1/(m^2 s^2)]: gamma = beta W^2 / omega_n^2.
    factor_two : bool, default False
        Double theta_e as eq. (5) prints it [ND].

    Returns
    -------
    params : Parameters
        The dimensionless model [ND] (one plectrum).
    scales : Scales
        Its SI scales [ND]: T [s], W [m], V [V], the load [Ω] and the modal model.

    Raises
    ------
    ParameterError
        load_ohm or length_scale not finite and > 0, zeta not finite and >= 0, or the
        resulting parameters invalid (e.g. w_d >= R).
    """
    for name, value in (("load_ohm", load_ohm), ("length_scale", length_scale)):
        if not (math.isfinite(value) and value > 0):
            raise ParameterError(name, value, "must be finite and > 0")
    if not (math.isfinite(zeta) and zeta >= 0):
        raise ParameterError("zeta", zeta, "must be finite and >= 0")
    mm = modal_model(h)
    w = mm.omega_n
    theta_e = mm.coupling_n_per_v**2 / (mm.modal_mass_kg * mm.capacitance_f * w**2)
    if factor_two:
        theta_e *= 2.0
    params = Parameters(eta=2.0 * zeta, gamma=beta / w**2 * length_scale**2, kappa=kappa, R=R,
                        omega=omega, phi0=phi0, w_d=w_d,
                        rho=1.0 / (load_ohm * mm.capacitance_f * w), theta_e=theta_e)
    V = w**2 * length_scale * mm.modal_mass_kg / mm.coupling_n_per_v
    return params, Scales(1.0 / w, length_scale, V, load_ohm, mm)


def load_for_rho(h: Harvester, rho: float) -> float:
    """The load resistance [ohm] that gives the dimensionless rho = 1/(R C_p omega_n).

    Parameters
    ----------
    h : Harvester
        The harvester [ND].
    rho : float
        The dimensionless load [ND].

    Returns
    -------
    float
        R_load = 1 / (rho C_p omega_n) [Ω].
    """
    mm = modal_model(h)
    return 1.0 / (rho * mm.capacitance_f * mm.omega_n)


# --- the bridge used by the CLI and the workflow -----------------------------------------

# Not in the paper's tables: the damping ratio follows from the paper's eta (= 2 zeta), the
# load from its rho, and the length scale W is a choice (with gamma = 0 it only sets units:
# W = 0.1 mm makes the baseline overlap w_d = 3 a 0.3 mm overlap and R = 300 a 30 mm radius).
DEFAULT_LENGTH_SCALE = 1e-4


def si_model(table, base: Parameters, load_ohm: float | None = None,
             length_scale: float = DEFAULT_LENGTH_SCALE, factor_two: bool = False):
    """(Parameters, Scales) for a harvester (a table 1/A1, a Harvester or a harvester file)
    with the plectrum of ``base``.

    eta, kappa, R, omega, w_d, phi0, gamma and n_plectra come from ``base`` (dimensionless);
    rho and theta_e from the table and the load. ``load_ohm=None`` picks the load that gives
    base.rho.

    Parameters
    ----------
    table : str, os.PathLike or Harvester
        The harvester, as for `harvester` [ND].
    base : Parameters
        The plectrum, damping and nonlinearity [ND].
    load_ohm : float, optional
        The load resistance [Ω]; default the one that gives ``base.rho``.
    length_scale : float, default 1e-4
        The length scale W [m] (`DEFAULT_LENGTH_SCALE`, 0.1 mm).
    factor_two : bool, default False
        Double theta_e as eq. (5) prints it [ND].

    Returns
    -------
    params : Parameters
        The dimensionless model [ND].
    scales : Scales
        Its SI scales [ND]: T [s], W [m], V [V], the load [Ω] and the modal model.

    Raises
    ------
    ParameterError
        An unknown table, or a bad value (as for `dimensionless`).
    """
    h = harvester(table)
    load = load_for_rho(h, base.rho) if load_ohm is None else float(load_ohm)
    params, scales = dimensionless(h, load, base.eta / 2.0, length_scale, base.kappa, base.R,
                                   base.omega, base.w_d, base.phi0, factor_two=factor_two)
    return params.replace(gamma=base.gamma, n_plectra=base.n_plectra), scales


def circuit_scales(scales: Scales) -> dict:
    """The SI scales of an interface circuit (`plectrum.circuits.from_si`): volts per
    unit y, the piezo's capacitance C_p [F] and omega_n [rad/s]."""
    return {"voltage": scales.V, "capacitance": scales.modal.capacitance_f,
            "omega_n": 1.0 / scales.T}


def circuit_summary_si(summary: dict, params: Parameters, scales: Scales) -> dict:
    """The circuit keys of a summary (`plectrum.results.CircuitResult.circuit_summary`)
    in SI: energies in uJ (the energy scale C_p V^2 theta_e, that of the load energy),
    voltages in V, the circuit's fields in SI (none for the resistor)."""
    if "circuit" not in summary:
        return {}
    from .circuits import make_circuit, to_si

    spec = dict(summary["circuit"])
    circuit = make_circuit(spec.pop("circuit"), **spec)
    uj = scales.energy(1.0, params.rho, params.theta_e) * 1e6
    out = {"circuit": to_si(circuit, circuit_scales(scales)),
           "circuit_loss_uj": summary["circuit_loss"] * uj,
           "voltage_v": summary["y"] * scales.V, "circuit_phase": summary["circuit_phase"],
           "circuit_events": summary["circuit_events"], "rms_voltage_v": None}
    if "storage_voltage" in summary:
        out["storage_voltage_v"] = summary["storage_voltage"] * scales.V
        out["stored_energy_uj"] = summary["stored_energy"] * uj
    return out


def _v(value, scale):
    return None if value is None else value * scale


def single_summary_si(summary: dict, params: Parameters, scales: Scales) -> dict:
    """The CLI's single-pluck keys in SI units (s, N s, mm, m/s, N, V, uJ).

    Force scale K W (K the modal stiffness), impulse K W T, energy as `Scales.energy`.

    Parameters
    ----------
    summary : dict
        ``SinglePluck.summary()`` [ND]: dimensionless values [T, W, W/T, V, E].
    params : Parameters
        The model that ran [ND] (its rho and theta_e convert the energy).
    scales : Scales
        The SI scales [ND].

    Returns
    -------
    dict
        separation_time_s [s], contact_end [ND], impulse_n_s [N s],
        release_displacement_mm [mm], release_velocity_m_per_s [m/s], max_contact_force_n
        [N], rms_voltage_v [V] (None stays None), rms_window_s [s], harvested_energy_uj
        [µJ], load_ohm [Ω]. The circuit's keys are `circuit_summary_si`'s.
    """
    K = scales.modal.modal_stiffness_n_per_m
    return {
        "separation_time_s": summary["separation_time"] * scales.T,
        "contact_end": summary["contact_end"],
        "impulse_n_s": summary["impulse"] * K * scales.W * scales.T,
        "release_displacement_mm": summary["release_displacement"] * scales.W * 1e3,
        "release_velocity_m_per_s": summary["release_velocity"] * scales.W / scales.T,
        "max_contact_force_n": summary["max_contact_force"] * K * scales.W,
        "rms_voltage_v": _v(summary["rms_voltage"], scales.V),
        "rms_window_s": [w * scales.T for w in summary["rms_window"]],
        "harvested_energy_uj": scales.energy(summary["harvested_energy"], params.rho,
                                             params.theta_e) * 1e6,
        "load_ohm": scales.load_ohm,
    }


def periodic_summary_si(summary: dict, params: Parameters, scales: Scales) -> dict:
    """The CLI's periodic-run keys in SI units (N s, V, uJ).

    Parameters
    ----------
    summary : dict
        ``PeriodicPluck.summary()`` [ND]: dimensionless values [W/T, V, E].
    params : Parameters
        The model that ran [ND] (its rho and theta_e convert the energy).
    scales : Scales
        The SI scales [ND].

    Returns
    -------
    dict
        plucked_passes [ND], impulses_n_s (per plucked pass) [N s], rms_voltage_v [V] (None
        stays None), harvested_energy_uj [µJ], passes [ND], load_ohm [Ω], and the former
        names plucked_revolutions and revolutions [ND], kept for one release.
    """
    K = scales.modal.modal_stiffness_n_per_m
    return {
        "plucked_passes": summary["plucked_passes"],
        "impulses_n_s": [i * K * scales.W * scales.T for i in summary["impulses"]],
        "rms_voltage_v": _v(summary["rms_voltage"], scales.V),
        "harvested_energy_uj": scales.energy(summary["harvested_energy"], params.rho,
                                             params.theta_e) * 1e6,
        "passes": summary["passes"],
        "load_ohm": scales.load_ohm,
        # former names, kept for one release (docs/cli.md)
        "plucked_revolutions": summary["plucked_passes"],
        "revolutions": summary["passes"],
    }


def parameter_report(table, base: Parameters, load_ohm: float | None = None,
                     length_scale: float = DEFAULT_LENGTH_SCALE) -> dict:
    """Dimensional and dimensionless parameters of a harvester (a table, a Harvester or a
    harvester file; ``plectrum params``), with base's plectrum and damping.

    Parameters
    ----------
    table : str, os.PathLike or Harvester
        The harvester, as for `harvester` [ND].
    base : Parameters
        The plectrum and damping [ND].
    load_ohm : float, optional
        The load resistance [Ω]; default the one that gives ``base.rho``.
    length_scale : float, default 1e-4
        The length scale W [m].

    Returns
    -------
    dict
        Each value in the unit its key states [ND]: table and source; the `ModalModel`
        fields (Hz, rad/s, kg, N/m, F, N/V); natural_frequency_fe_hz [Hz] and
        fe_relative_difference [ND] (`hermite_fe_frequency`); e31_c_per_m2 [C/m^2];
        load_ohm [Ω]; eta, rho, theta_e, theta_e_with_factor_two, kappa [ND];
        contact_stiffness_n_per_m [N/m]; time_scale_s [s], length_scale_m [m],
        voltage_scale_v [V]; plectrum_radius_m and overlap_m [m]; clamp_strain_per_tip_mm
        and clamp_strain_per_tip_mm_static, strain per mm of tip deflection [1/mm].
    """
    h = harvester(table)
    params, scales = si_model(table, base, load_ohm, length_scale)
    mm = scales.modal
    fe = hermite_fe_frequency(h)
    return {
        "table": h.name,
        "source": h.source,
        **{k: v for k, v in mm.as_dict().items() if k != "harvester"},
        "natural_frequency_fe_hz": fe / (2 * math.pi),
        "fe_relative_difference": fe / mm.omega_n - 1.0,
        "e31_c_per_m2": h.e31,
        "load_ohm": scales.load_ohm,
        "eta": params.eta,
        "rho": params.rho,
        "theta_e": params.theta_e,
        "theta_e_with_factor_two": 2.0 * params.theta_e,
        "kappa": params.kappa,
        "contact_stiffness_n_per_m": params.kappa * mm.modal_stiffness_n_per_m,
        "time_scale_s": scales.T,
        "length_scale_m": scales.W,
        "voltage_scale_v": scales.V,
        "plectrum_radius_m": params.R * scales.W,
        "overlap_m": params.w_d * scales.W,
        "clamp_strain_per_tip_mm": clamp_strain_per_tip(h) * 1e-3,
        "clamp_strain_per_tip_mm_static": clamp_strain_per_tip(h, "static") * 1e-3,
    }
