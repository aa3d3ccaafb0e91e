"""Harvester and device files: the YAML schema, its checks and the loaders.

A harvester file (`load_harvester`) describes the beam; a device file (`load_device`) adds
the rotor, the load and the design limits. Every field is checked once, and an error names
the file and the field's dotted path (`HarvesterFileError`). Light to import: the workflow
checks a device file while it parses the Snakefile.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

from ..parameters import ParameterError, baseline
from .beam import modal_model
from .harvester import Harvester, Layer

__all__ = ["BUILTIN", "Device", "EPS0", "FIELD_RANGES", "HARVESTER_DIR", "HARVESTER_KEYS",
           "HarvesterFileError", "LAYER_FIELDS", "LIMIT_KEYS", "Limits", "PIEZO_COUPLING",
           "PIEZO_PERMITTIVITY", "ROTOR_KEYS", "Rotor", "TABLES", "TABLE_1", "TABLE_A1",
           "check_keys", "harvester", "load_device", "load_harvester", "positive_field",
           "read_yaml"]

# --- harvester files (config/harvesters, shipped in plectrum/harvesters) -----------------

EPS0 = 8.8541878128e-12  # F/m
HARVESTER_DIR = Path(__file__).resolve().parents[1] / "harvesters"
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
HARVESTER_KEYS = ("name", "source", "layers", "substrate", "piezo", "damping_ratio",
                  "tip_mass_g", "rotor", "load_kohm", "limits")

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
    "max_strain": (1e-9, 1.0), "tip_mass_g": (1e-6, 1e5),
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
    data : dict
        The parsed YAML mapping [ND] (its fields not checked here), or ``source`` itself
        if it is a dict.
    label : str
        The file's name, or ``"harvester"`` for a mapping [ND].

    Raises
    ------
    HarvesterFileError
        The file cannot be read, is not valid YAML, gives a key twice, or holds anything but
        a mapping (empty, a scalar, a list).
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
    ``damping_ratio`` in [0, 1) (or a list of them, one per mode from mode 1), optional
    ``source`` and ``tip_mass_g`` (a point mass at the free end, g); a device file's ``rotor``,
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
    zetas = _damping(label, data["damping_ratio"])
    tip = data.get("tip_mass_g", 0.0)
    if tip != 0.0 or isinstance(tip, bool):
        tip = positive_field(label, "tip_mass_g", tip)
    return Harvester(str(data["name"]), substrate, piezo, e31, eps, str(data.get("source", "")),
                     zetas[0], float(tip) * 1e-3, zetas if len(zetas) > 1 else ())


def _damping(label: str, given) -> tuple[float, ...]:
    """``damping_ratio``: one zeta for every mode, or a list of the measured ones (mode 1
    first), each a number in [0, 1)."""
    values = given if isinstance(given, list) and given else [given]
    for i, zeta in enumerate(values):
        key = "damping_ratio" if not isinstance(given, list) else f"damping_ratio[{i}]"
        if isinstance(zeta, bool) or not isinstance(zeta, int | float) or not 0 <= zeta < 1:
            raise HarvesterFileError(f"{label}.{key}", zeta, "must be a number in [0, 1) (or "
                                     "a list of them, one per mode from mode 1)")
    return tuple(float(z) for z in values)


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
