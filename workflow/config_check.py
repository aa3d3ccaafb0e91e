"""The workflow config's check: JSON schema, finite numbers, cross-field consistency and the
library's size guard, raising one :class:`ConfigError` that names the field before any job
runs.

It lives beside the workflow because it knows the config's figures and studies (``fig2``,
``fig5.overlaps``, ``design``...); every numeric limit it applies is the library's own
(:mod:`plectrum.validation`), so a config and a library call are refused by the same rule.
The workflow imports it from ``workflow/rules/common.smk``; ``tests/test_config_fuzz.py``
drives it in one process with hundreds of bad configs.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from pathlib import Path

from plectrum.parameters import ParameterError, Parameters
from plectrum.validation import (
    MAX_REVOLUTIONS,
    MAX_SAMPLES,
    MAX_SPAN,
    check_count,
    check_memory,
    check_method_domain,
    check_periodic,
    check_solver,
    check_span,
    check_stiffness,
    check_sweep,
    zone_time,
)

__all__ = ["ConfigError", "config_check", "default_schema_path", "validate_config"]


class ConfigError(ValueError):
    """An invalid workflow config; ``field`` is the dotted path of the offending entry."""

    def __init__(self, field: str, value, reason: str):
        self.field = field
        self.value = value
        shown = repr(value)
        if len(shown) > 60:
            shown = shown[:57] + "..."
        super().__init__(f"config: invalid {field}={shown}: {reason}")


def default_schema_path() -> Path:
    """The schema beside this file: workflow/schemas/config.schema.yaml."""
    return Path(__file__).resolve().parent / "schemas" / "config.schema.yaml"


def _path(parts) -> str:
    out = ""
    for p in parts:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out or "(top level)"


def _walk_finite(node, parts=()):
    if isinstance(node, Mapping):
        for k, v in node.items():
            _walk_finite(v, (*parts, k))
    elif isinstance(node, list | tuple):
        for i, v in enumerate(node):
            _walk_finite(v, (*parts, i))
    elif isinstance(node, float) and not math.isfinite(node):
        raise ConfigError(_path(parts), node, "must be a finite number (NaN and inf are "
                          "refused)")


def _set_defaults(schema, node, root):
    """Fill schema defaults into ``node`` (as snakemake.utils.validate does)."""
    if "$ref" in schema:
        schema = _resolve(root, schema["$ref"])
    if not isinstance(node, dict):
        return
    for key, sub in schema.get("properties", {}).items():
        sub_r = _resolve(root, sub["$ref"]) if "$ref" in sub else sub
        if key not in node and "default" in sub_r:
            node[key] = sub_r["default"]
        if key in node:
            _set_defaults(sub_r, node[key], root)


def _resolve(root, ref: str):
    node = root
    for part in ref.lstrip("#/").split("/"):
        node = node[part]
    return node


def _schema_error(err) -> ConfigError:
    if err.validator in ("anyOf", "oneOf") and err.context:
        # "valid under none of the alternatives": name the deepest failure, i.e. inside the
        # alternative the value's shape matched (design.map.omega.min, not design.map.omega)
        deepest = max(len(e.absolute_path) for e in err.context)
        err = next(e for e in err.context if len(e.absolute_path) == deepest)
    parts = list(err.absolute_path)
    if err.validator == "required":
        missing = err.message.split("'")[1] if "'" in err.message else err.message
        return ConfigError(_path([*parts, missing]), None, "is required")
    if err.validator == "additionalProperties":
        extra = sorted(set(err.instance) - set(err.schema.get("properties", {})))
        name = extra[0] if extra else "?"
        return ConfigError(_path([*parts, name]), err.instance.get(name),
                           "is not a known key here (typo?)")
    reason = err.message
    if err.validator in ("type", "enum", "minimum", "maximum", "exclusiveMinimum",
                         "exclusiveMaximum", "minItems", "maxItems"):
        reason = {"type": f"must be of type {err.validator_value}",
                  "enum": f"must be one of {err.validator_value}",
                  "minimum": f"must be >= {err.validator_value}",
                  "maximum": f"must be <= {err.validator_value}",
                  "exclusiveMinimum": f"must be > {err.validator_value}",
                  "exclusiveMaximum": f"must be < {err.validator_value}",
                  "minItems": f"must have at least {err.validator_value} entries",
                  "maxItems": f"must have at most {err.validator_value} entries",
                  }[err.validator]
    return ConfigError(_path(parts), err.instance, reason)


def _load_schema(schema):
    if isinstance(schema, Mapping):
        return schema
    import yaml

    path = Path(schema) if schema is not None else default_schema_path()
    return yaml.safe_load(path.read_text())


def _strict_types(schema):
    """Draft 2020-12 validator in which 'integer' means a YAML integer: 1e300 (a float) is
    not an integer even though it has no fractional part; True is neither number nor int."""
    import jsonschema

    base = jsonschema.Draft202012Validator
    checker = base.TYPE_CHECKER.redefine_many({
        "integer": lambda _c, v: isinstance(v, int) and not isinstance(v, bool),
        "number": lambda _c, v: isinstance(v, int | float) and not isinstance(v, bool),
    })
    return jsonschema.validators.extend(base, type_checker=checker)(schema)


# Cross-field and size checks, each ``check(config)`` raising ConfigError. Blocks absent from
# the config are skipped, so a new validated block (e.g. ``design:``) adds its own check with
# ``@config_check`` and its own schema entry, and nothing else changes.
CONFIG_CHECKS: list[Callable[[dict], None]] = []


def config_check(fn):
    CONFIG_CHECKS.append(fn)
    return fn


def validate_config(config: dict, schema=None) -> dict:
    """Validate a workflow config in place (defaults filled) or raise one ConfigError.

    Order: finite numbers everywhere, then the JSON schema (types, ranges, integer bounds,
    no unknown keys), then the registered cross-field and size checks. ``schema``: a dict or
    a path (default: the source tree's workflow/schemas/config.schema.yaml).
    """
    if not isinstance(config, Mapping):
        raise ConfigError("(top level)", config, "must be a mapping")
    _walk_finite(config)
    root = _load_schema(schema)
    errors = sorted(_strict_types(root).iter_errors(config),
                    key=lambda e: (len(list(e.absolute_path)), list(map(str, e.absolute_path))))
    if errors:
        import jsonschema

        raise _schema_error(jsonschema.exceptions.best_match(errors)
                            if len(errors) > 1 else errors[0])
    _set_defaults(root, config, root)
    for check in CONFIG_CHECKS:
        try:
            check(config)
        except KeyError:  # a block or key it reads is absent, and the schema allows that
            continue
    return config


def _param_error(prefix, exc: ParameterError):
    return ConfigError(f"{prefix}.{exc.name}", exc.value, str(exc).split(": ", 1)[-1])


def _baseline(config, prefix="baseline", **changes) -> Parameters:
    """The baseline Parameters with ``changes``; an invalid field is named under ``prefix``
    when it is one of the changes (e.g. fig2.w_d), under baseline otherwise."""
    try:
        return Parameters(**{**config["baseline"], **changes})
    except ParameterError as exc:
        where = prefix if exc.name in changes else "baseline"
        raise _param_error(where, exc) from None


def _mdtm_domain(field, value, params):
    """fig2 and the error study run mdtm: its domain, reported on the config's own field."""
    try:
        check_method_domain(params, "mdtm")
    except ParameterError as exc:
        raise ConfigError(field, value, f"outside method mdtm's domain: {exc}") from None


def _guard(field, fn, *args):
    """Run a library check; a ParameterError becomes a ConfigError naming ``field``."""
    try:
        return fn(*args)
    except ParameterError as exc:
        raise ConfigError(field, exc.value, str(exc).split(": ", 1)[-1]) from None


@config_check
def _check_model(config):
    base = _baseline(config)
    t_end = config["single"]["t_end"]
    if isinstance(t_end, int | float) and t_end > 0:
        try:
            check_stiffness(base, float(t_end), zone_time(base))
        except ParameterError as exc:
            raise _param_error("baseline", exc) from None
    s = config["solver"]
    # the workflow runs rk and taylor at these tolerances: the stricter (rk) range applies
    try:
        check_solver(s["rtol"], s["atol"], "rk")
    except ParameterError as exc:
        raise ConfigError(f"solver.{exc.name}", exc.value, str(exc).split(": ", 1)[-1]) \
            from None


def _index_check(config, fig, src, key):
    n = len(config[src][key])
    for i, p in enumerate(config[fig]["points"]):
        if not 0 <= p < n:
            raise ConfigError(f"{fig}.points[{i}]", p, f"must be an index into {src}.{key} "
                              f"(0 ... {n - 1}, {n} entries)")


def _sweep_check(field, grid):
    if not grid["min"] < grid["max"]:
        raise ConfigError(f"{field}.max", grid["max"], f"must be > {field}.min = {grid['min']}")


def _overlap_check(field, w_d, R):
    if not 0 < w_d < R:
        raise ConfigError(field, w_d, f"must satisfy 0 < w_d < R (baseline.R = {R})")


def _t_end_check(field, t_end, w_d, R, speed, vary, source):
    """A single pluck's t_end (``field``) must pass the zone exit asin(w_d/R)/omega of the
    pluck at ``speed`` (named by ``source``)."""
    if vary != "omega":  # vary = radius: omega is the baseline's, R = speed / omega
        return
    t_geo = math.asin(min(w_d / R, 1.0)) / (speed / R)
    if not t_end > t_geo:
        raise ConfigError(field, t_end, f"must exceed the contact zone exit {t_geo:.6g} of "
                          f"the pluck at v_p = {speed:g}, w_d = {w_d:g} ({source})")


@config_check
def _check_scenarios(config):
    base = _baseline(config)
    R, w0, speed0 = base.R, base.w_d, base.plucking_speed
    single = config["single"]
    t_end, vary = single["t_end"], single.get("vary", "omega")
    _guard("single.t_end", lambda: _span_limit(t_end))
    _guard("single.n_samples", check_count, "n_samples", single["n_samples"], 2, MAX_SAMPLES,
           "size limit")
    _guard("single.n_samples", check_memory, "n_samples", single["n_samples"], single["n_samples"])
    # Fig. 2
    f2 = config["fig2"]
    _overlap_check("fig2.w_d", f2["w_d"], R)
    _t_end_check("fig2.t_end", f2["t_end"], f2["w_d"], R, f2["speed"], vary, "fig2")
    _guard("fig2.t_end", lambda: _span_limit(f2["t_end"]))
    p2 = _baseline(config, "fig2", w_d=f2["w_d"], gamma=f2["gamma"]).with_speed(f2["speed"])
    _mdtm_domain("fig2.speed", f2["speed"], p2)
    # Figs. 3-6
    _sweep_check("fig3.sweep", config["fig3"]["sweep"])
    _sweep_check("fig5.sweep", config["fig5"]["sweep"])
    for fig in ("fig3", "fig5"):
        _guard(f"{fig}.sweep.n", check_sweep, config[fig]["sweep"]["n"], "n")
    for i, w in enumerate(config["fig5"]["overlaps"]):
        _overlap_check(f"fig5.overlaps[{i}]", w, R)
        _t_end_check("single.t_end", t_end, w, R, speed0, vary, f"fig5.overlaps[{i}]")
    _overlap_check("fig5.sweep.max", config["fig5"]["sweep"]["max"], R)
    _t_end_check("single.t_end", t_end, config["fig5"]["sweep"]["max"], R, speed0, vary,
                 "fig5.sweep.max")
    for i, s in enumerate(config["fig3"]["speeds"]):
        _t_end_check("single.t_end", t_end, w0, R, s, vary, f"fig3.speeds[{i}]")
    _t_end_check("single.t_end", t_end, w0, R, config["fig3"]["sweep"]["min"], vary,
                 "fig3.sweep.min")
    _index_check(config, "fig4", "fig3", "speeds")
    _index_check(config, "fig6", "fig5", "overlaps")


def _span_limit(span):
    if span > MAX_SPAN:
        raise ParameterError("t_end", span, f"must be <= {MAX_SPAN:g} (size limit)")


@config_check
def _check_periodic(config):
    base = _baseline(config)
    per = config["periodic"]
    cases = {"fig7.a": config["fig7"]["a"], "fig7.b": config["fig7"]["b"],
             "fig8": config["fig8"]}
    for name, case in cases.items():
        try:
            p = base.replace(omega=case["omega"])
        except ParameterError as exc:
            raise ConfigError(f"{name}.omega", case["omega"], str(exc).split(": ", 1)[-1]) \
                from None
        try:
            check_periodic(p, "rk", case["revolutions"], per.get("zone", "rising"), None,
                           per.get("dt_sample", 0.05), config["solver"]["rtol"],
                           config["solver"]["atol"])
        except ParameterError as exc:
            field = {"revolutions": f"{name}.revolutions", "dt_sample": "periodic.dt_sample",
                     "rtol": "solver.rtol", "atol": "solver.atol"}.get(exc.name,
                                                                     f"{name}.{exc.name}")
            raise ConfigError(field, exc.value, str(exc).split(": ", 1)[-1]) from None
    for i, (omega, revs) in enumerate(config.get("errata", {}).get("zone_cases", [])):
        field = f"errata.zone_cases[{i}]"
        for j, v in enumerate((omega, revs)):
            if isinstance(v, bool) or not isinstance(v, int | float):
                raise ConfigError(f"{field}[{j}]", v, "must be a number")
        if not omega > 0:
            raise ConfigError(f"{field}[0]", omega, "must be > 0 (omega)")
        if not (isinstance(revs, int) and 1 <= revs <= MAX_REVOLUTIONS):
            raise ConfigError(f"{field}[1]", revs, f"must be a whole number in [1, "
                              f"{MAX_REVOLUTIONS}] (revolutions)")
        _guard(f"{field}[0]", check_span, "omega", omega, (revs + 1.5) * 2 * math.pi / omega)


@config_check
def _check_errata(config):
    e = config["errata"]
    w = e["rms_windows"]
    _sweep_check("errata.rms_windows", w)
    t_end = config["single"]["t_end"]
    if w["max"] > t_end:
        raise ConfigError("errata.rms_windows.max", w["max"], "must be <= single.t_end = "
                          f"{t_end} (an RMS window must lie inside the simulated span)")
    _guard("errata.rms_windows.n", check_sweep, w["n"], "n")
    base = _baseline(config)
    for key in ("speeds", "overlap_speeds"):
        if key not in e:
            continue
        _guard(f"errata.{key}", check_sweep, len(e[key]), key)
        for i, s in enumerate(e[key]):
            _t_end_check("single.t_end", t_end, base.w_d, base.R, s,
                         config["single"].get("vary", "omega"), f"errata.{key}[{i}]")


@config_check
def _check_error_study(config):
    st = config["error_study"]
    base = _baseline(config)
    _guard("error_study.t_end", lambda: _span_limit(st["t_end"]))
    for name, case in st["cases"].items():
        _overlap_check(f"error_study.cases.{name}.w_d", case["w_d"], base.R)
        _t_end_check("error_study.t_end", st["t_end"], case["w_d"], base.R, case["speed"],
                     "omega", f"error_study.cases.{name}")
        for g in st["gammas"]:
            p = base.replace(w_d=case["w_d"], gamma=g).with_speed(case["speed"])
            _mdtm_domain(f"error_study.cases.{name}.speed", case["speed"], p)


@config_check
def _check_appendix_b(config):
    a = config["appendix_b"]
    span_s = (a["revolutions"] + a["free_periods"] + 1) / a["pluck_frequency_hz"]
    n = span_s / (a["dt_ms"] * 1e-3)
    if n > MAX_SAMPLES:
        raise ConfigError("appendix_b.dt_ms", a["dt_ms"], f"gives {n:.3g} samples, more than "
                          f"the limit {MAX_SAMPLES}")


def _axis(spec):
    """A config axis' values (a list, or {min, max, n[, log]}), without numpy."""
    if isinstance(spec, Mapping):
        lo, hi, n = float(spec["min"]), float(spec["max"]), int(spec["n"])
        if n == 1:
            return [lo]
        if spec.get("log", False):
            return [lo * (hi / lo) ** (i / (n - 1)) for i in range(n)]
        return [lo + (hi - lo) * i / (n - 1) for i in range(n)]
    return [float(v) for v in spec]


@config_check
def _check_circuits(config):
    """The circuit studies' circuits built by plectrum.circuits (each field named under
    circuits.), their grids within the library's size limits, every rotation rate a valid
    periodic run, and the charging harvester readable."""
    from plectrum import circuits as C
    from plectrum.physical import HarvesterFileError, harvester
    from plectrum.validation import check_grid

    c = config["circuits"]
    yd = c["diode_drop"]
    voltages = _axis(c["voltages"])
    made = {"storage": lambda: C.Storage(diode_drop=yd, **c["storage"]),
            "sece": lambda: C.SECE(**c["sece"]),
            "sshi": lambda: C.SSHI(voltage=voltages[0], diode_drop=yd, **c["sshi"]),
            "voltages": lambda: [C.Battery(v, yd) for v in voltages]}
    for key, build in made.items():
        try:
            build()
        except ParameterError as exc:
            field = exc.name.split(".")[-1]
            where = f"circuits.{key}" if key == "voltages" else f"circuits.{key}.{field}"
            if field == "diode_drop":
                where = "circuits.diode_drop"
            raise ConfigError(where, exc.value, str(exc).split(": ", 1)[-1]) from None
    for key in ("voltages",):
        if isinstance(c[key], Mapping) and c[key]["n"] > 1:
            _sweep_check(f"circuits.{key}", c[key])
    n_cells = len(_axis(c["gain"]["omega"])) * len(_axis(c["gain"]["w_d"])) * len(voltages)
    _guard("circuits.gain", check_grid, n_cells, "cells")
    _guard("circuits.speeds.omega", check_grid, len(_axis(c["speeds"]["omega"])) * len(voltages),
           "cells")
    base = _baseline(config)
    zone = config["periodic"]["zone"]
    for where, omegas in (("circuits.speeds.omega", _axis(c["speeds"]["omega"])),
                          ("circuits.gain.omega", _axis(c["gain"]["omega"]))):
        for w in (min(omegas), max(omegas)):
            _guard(where, check_periodic, base.replace(omega=w), c["method"], c["revolutions"],
                   zone, None, 1e300, 1e-10, 1e-12)
    for w_d in _axis(c["gain"]["w_d"]):
        _overlap_check("circuits.gain.w_d", w_d, base.R)
    ch = c["charging"]
    try:
        harvester(ch["harvester"])
    except (HarvesterFileError, ParameterError, OSError) as exc:
        raise ConfigError("circuits.charging.harvester", ch["harvester"], str(exc)) from None
    _guard("circuits.charging.dt_sample", check_periodic, base, c["method"], ch["passes"],
           zone, None, ch["dt_sample"], 1e-10, 1e-12)


@config_check
def _check_modes(config):
    """The modes study: every mode count within what the device's beam resolves
    (plectrum.physical.max_modes), the pluck and the map's cells valid runs of the device
    (named under modes.), and the map within the library's size limit."""
    from plectrum.design.devices import DesignInputError, device_model
    from plectrum.physical import HarvesterFileError, load_device, max_modes
    from plectrum.validation import check_grid

    m = config["modes"]
    try:
        device = load_device(config["harvester"])
    except (HarvesterFileError, OSError, ValueError):
        return  # the workflow names a bad device file itself (common.smk, "harvester")
    limit = max_modes(device.harvester)
    for where in ("pluck", "map"):
        bad = [n for n in m[where]["modes"] if n > limit]
        if bad:
            raise ConfigError(f"modes.{where}.modes", m[where]["modes"],
                              f"{bad[0]} modes: the beam of {device.harvester.name} resolves "
                              f"at most {limit} (plectrum.physical.max_modes)")
    rpms, overlaps = _axis(m["map"]["rpm"]), _axis(m["map"]["overlap_mm"])
    _guard("modes.map", check_grid, len(rpms) * len(overlaps) * len(m["map"]["modes"]), "cells")
    p = m["pluck"]
    for where, rpm, ov in (("modes.pluck", p["rpm"], p["overlap_mm"]),
                           ("modes.map", min(rpms), max(overlaps)),
                           ("modes.map", max(rpms), max(overlaps))):
        try:
            params, sc = device_model(device, rpm, ov)
        except DesignInputError as exc:
            raise ConfigError(f"{where}.{exc.name}", exc.value, exc.reason) from None
        if where == "modes.pluck":
            exit_ms = math.asin(params.w_d / params.R) / params.omega * sc.T * 1e3
            if p["window_ms"] <= exit_ms and p["t_end"] <= exit_ms * 1e-3 / sc.T:
                raise ConfigError("modes.pluck.rpm", p["rpm"], f"is too slow: the contact "
                                  f"zone lasts {exit_ms:.3g} ms, beyond window_ms and t_end")
            if p["window_ms"] <= exit_ms:
                raise ConfigError("modes.pluck.window_ms", p["window_ms"],
                                  f"must exceed the contact zone's exit, {exit_ms:.3g} ms")
            if p["t_end"] <= exit_ms * 1e-3 / sc.T:
                raise ConfigError("modes.pluck.t_end", p["t_end"], "must exceed the contact "
                                  f"zone's exit, {exit_ms * 1e-3 / sc.T:.3g}")
