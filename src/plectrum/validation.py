"""One validation layer for every entry point: library drivers, the CLI and the workflow.

Bad input must never become a wrong answer. This module holds, in one place:

* the solver tolerances each method accepts (:func:`check_solver`);
* the size guard, applied before any compute (:func:`check_single`, :func:`check_periodic`,
  :func:`check_sweep`): samples, revolutions, time span and a memory estimate, each refusal
  naming the field, its value and the limit;
* the domain of each method (:func:`check_method_domain`): where ``mdtm`` is refused and why,
  and the a-posteriori error estimate it carries elsewhere (:func:`judge_mdtm`);
* the explanation of an integrator failure in the user's terms (:func:`integration_failure`),
  e.g. a softening spring (gamma < 0) whose pluck escapes over the barrier 1/(4|gamma|);
* the workflow config check (:func:`validate_config`): the JSON schema, finite numbers,
  cross-field consistency and the same size guard, raising one :class:`ConfigError` that names
  the field before any job runs.

Numbers here are limits, not physics: the physics lives in the drivers.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Mapping
from pathlib import Path

from .parameters import ParameterError, Parameters, SimulationError

__all__ = ["ATOL_RANGE", "BYTES_PER_EVENT", "BYTES_PER_SAMPLE", "ConfigError", "MAX_GRID_CELLS",
           "MAX_MEMORY_BYTES", "MAX_REVOLUTIONS", "MAX_SAMPLES", "MAX_SPAN", "MAX_STIFFNESS",
           "MAX_SWEEP_POINTS", "MDTM_CHECK_RTOL", "MDTM_MAX_GAMMA",
           "MDTM_MIN_OMEGA", "MDTM_VERIFIED", "MDTM_WARN_THRESHOLD", "MdtmAccuracyWarning",
           "RTOL_RANGE", "check_grid", "check_method_domain", "check_periodic", "check_single",
           "check_solver", "check_stiffness", "check_sweep", "config_check", "default_schema_path",
           "integration_failure", "judge_mdtm", "mdtm_needs_reference", "rates", "validate_config",
           "zone_time"]

# --- tolerances ---------------------------------------------------------------------------

# rtol below 1e-14 is under DP5's round-off floor (the step size underflows); above 1e-3 the
# event-located contact times lose their meaning (rtol 0.5 gave a harvested energy of
# -5.3e5 for 240.6). The Taylor stepper picks its order from the tolerance and reaches 1e-16.
RTOL_RANGE = {"rk": (1e-14, 1e-3), "taylor": (1e-16, 1e-3)}
ATOL_RANGE = (1e-18, 1e-3)

# --- size guard ---------------------------------------------------------------------------

MAX_SAMPLES = 5_000_000  # samples of one series (~120 bytes each with the pandas table)
MAX_REVOLUTIONS = 10_000  # zone passes of one periodic run
MAX_SPAN = 1.0e6  # dimensionless time units of one run (~160 000 natural periods)
MAX_SWEEP_POINTS = 100_000  # plucks of one pluck_sweep (~1 ms each)
MAX_GRID_CELLS = 10_000_000  # cells of one exact (linear) sweep grid
MAX_MEMORY_BYTES = 2 * 1024**3  # estimated memory of one run's arrays
# (fastest rate of the model) x (time it acts): beyond this an explicit step underflows or
# runs out of steps, and the closed form's root scan would never end.
MAX_STIFFNESS = 1e7
BYTES_PER_SAMPLE = 8 * (6 + 9)  # engine sample columns + the series table
BYTES_PER_EVENT = 8 * 11 * 64  # event-log rows reserved per zone pass

# --- mdtm's domain ------------------------------------------------------------------------

# Measured against rk (rtol 1e-10) on 346 single plucks (w_d 0.5 ... 299.9, v_p 0.05 ... 90,
# baseline eta, kappa, rho, theta_e, gamma = 0): the 173 inside both limits agree in impulse
# and harvested energy to <= 5e-9 relative. Below omega = 1e-3 the forcing poles +-i omega of the
# contact phase are resolved poorly (errors 1e-5 ... 7e-3: v_p = 0.2, 0.1, 0.05 give 2e-3,
# 5e-4, 1e-2 in impulse or energy). Long zone passes (slow plucks, w_d near R), where the beam
# chatters, are right since the crossing search follows slope sign changes (24 to 75 episodes,
# zone passes of 8.6 to 50 time units: <= 4e-7); before, re-contacts were missed (v_p = 0.01:
# impulse 0.575 for 448.7; w_d = 299.9 at v_p = 24: 1783 for 3713).
MDTM_MIN_OMEGA = 1e-3
# The same comparison over kappa, eta, rho, theta_e one at a time (five plucks each, against
# taylor at rtol 1e-11): <= 3e-7 inside this box; outside it up to 3e-4 (kappa 3000 at
# v_p = 1), 3e2 (rho = 1000). Inside the box at gamma = 0 mdtm runs unchecked; outside it the
# a-posteriori estimate runs and refuses a result above MDTM_WARN_THRESHOLD.
MDTM_VERIFIED = {"kappa": (1.0, 1e3), "eta": (0.0, 1.0), "rho": (0.1, 30.0),
                 "theta_e": (1e-4, 10.0)}
# Above this the single-stage form is meaningless (its energy error is ~100 % at 0.1).
MDTM_MAX_GAMMA = 1.0
# Above this relative difference from a taylor run (impulse or harvested energy) mdtm warns.
MDTM_WARN_THRESHOLD = 1e-3
MDTM_CHECK_RTOL = 1e-9  # the estimate's own error ~1e-8, far below the threshold


class MdtmAccuracyWarning(UserWarning):
    """mdtm's a-posteriori error estimate exceeds MDTM_WARN_THRESHOLD."""


def _range_error(name, value, lo, hi):
    raise ParameterError(name, value, f"must lie in [{lo:g}, {hi:g}]")


def check_solver(rtol, atol, method: str = "rk") -> tuple[float, float]:
    """rtol and atol as floats, refused outside the range ``method`` supports."""
    lo, hi = RTOL_RANGE.get(method, RTOL_RANGE["rk"])
    out = []
    for name, value, (a, b) in (("rtol", rtol, (lo, hi)), ("atol", atol, ATOL_RANGE)):
        v = _real(name, value)
        if not a <= v <= b:
            _range_error(name, value, a, b)
        out.append(v)
    return out[0], out[1]


def _real(name, value) -> float:
    if isinstance(value, bool):
        raise ParameterError(name, value, "must be a real number")
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(name, value, "must be a real number") from None
    if not math.isfinite(v):
        raise ParameterError(name, value, "must be finite")
    return v


def _count(name, value, minimum: int, maximum: int, what: str) -> int:
    """A whole number in [minimum, maximum]; ``what`` says what the limit guards."""
    if isinstance(value, bool):
        raise ParameterError(name, value, "must be a whole number")
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(name, value, "must be a whole number") from None
    if not math.isfinite(v) or v != math.floor(v):
        raise ParameterError(name, value, "must be a whole number")
    if v < minimum:
        raise ParameterError(name, value, f"must be >= {minimum}")
    if v > maximum:
        raise ParameterError(name, value, f"must be <= {maximum} ({what})")
    return int(v)


def _memory(name, value, n_samples, revolutions=1):
    need = n_samples * BYTES_PER_SAMPLE + (revolutions + 1) * BYTES_PER_EVENT
    if need > MAX_MEMORY_BYTES:
        raise ParameterError(name, value, f"asks for {need / 1024**3:.3g} GiB of arrays, more "
                             f"than the limit {MAX_MEMORY_BYTES / 1024**3:g} GiB")


def _span(name, value, span):
    if span > MAX_SPAN:
        raise ParameterError(name, value, f"makes the run span {span:.6g} time units, more "
                             f"than the limit {MAX_SPAN:g}")


def rates(params: Parameters) -> tuple[dict, dict]:
    """The model's fastest rates (1/time) out of and in contact, per parameter: natural
    frequency 1, damping eta, circuit rho, coupling sqrt(theta_e), Duffing sqrt(3|gamma|) x
    at x ~ max(w_d, 1), contact sqrt(1 + kappa)."""
    x = max(params.w_d, 1.0)
    free = {"eta": params.eta, "rho": params.rho, "theta_e": math.sqrt(params.theta_e),
            "gamma": math.sqrt(3.0 * abs(params.gamma)) * x}
    return free, {**free, "kappa": math.sqrt(1.0 + params.kappa)}


def check_stiffness(params: Parameters, span: float, contact_span: float) -> None:
    """Refuse a model so stiff that no solver finishes: rate x time above MAX_STIFFNESS,
    naming the parameter with the fastest rate."""
    free, contact = rates(params)
    name = max(contact, key=lambda k: contact[k] * (contact_span + (span if k in free else 0)))
    cost = max(1.0, *free.values()) * span + max(1.0, *contact.values()) * contact_span
    if cost > MAX_STIFFNESS:
        value = getattr(params, name)
        raise ParameterError(name, value, f"makes the model too stiff to integrate: rate x "
                             f"time {cost:.3g} > {MAX_STIFFNESS:g} (fastest rate "
                             f"{contact[name]:.3g} from {name})")


def check_single(params: Parameters, method: str, t_end, n_samples, rtol, atol) -> None:
    """Everything a single pluck needs checked before it runs (``params`` at its speed)."""
    t_end = _real("t_end", t_end)
    if t_end > MAX_SPAN:
        raise ParameterError("t_end", t_end, f"must be <= {MAX_SPAN:g} (size limit)")
    n = _count("n_samples", n_samples, 2, MAX_SAMPLES, "size limit")
    _memory("n_samples", n_samples, n)
    if method in RTOL_RANGE:
        check_solver(rtol, atol, method)
    check_stiffness(params, max(t_end, 0.0), zone_time(params))
    check_method_domain(params, method, "rising")


def check_periodic(params: Parameters, method: str, revolutions, zone, t_end, dt_sample,
                   rtol, atol) -> None:
    """Everything a periodic run needs checked before it runs, zone passes included."""
    n = _count("revolutions", revolutions, 1, MAX_REVOLUTIONS, "size limit")
    # the run ends half a period after the last pass (or at t_end): at most n + 1.5 periods
    if t_end is None:
        span = (n + 1.5) * params.period
        if span > MAX_SPAN:
            raise ParameterError("omega", params.omega, f"with revolutions={n} makes the run "
                                 f"span {span:.6g} time units, more than the limit {MAX_SPAN:g}")
    else:
        span = _real("t_end", t_end)
        _span("t_end", t_end, span)
    dt = _real("dt_sample", dt_sample)
    if dt <= 0:
        raise ParameterError("dt_sample", dt_sample, "must be > 0")
    n_samples = span / dt + 2
    if n_samples > MAX_SAMPLES:
        raise ParameterError("dt_sample", dt_sample, f"gives {n_samples:.3g} samples over "
                             f"{span:.6g} time units, more than the limit {MAX_SAMPLES}")
    _memory("dt_sample", dt_sample, n_samples, n)
    if method in RTOL_RANGE:
        check_solver(rtol, atol, method)
    check_stiffness(params, max(span, 0.0), min(n * zone_time(params, zone), max(span, 0.0)))
    check_method_domain(params, method, zone)


def check_sweep(n_points, name: str = "sweep") -> int:
    """A sweep's number of plucks, refused above MAX_SWEEP_POINTS."""
    return _count(name, n_points, 1, MAX_SWEEP_POINTS, "size limit, ~1 ms per pluck")


def check_grid(n_cells, name: str = "grid") -> int:
    """Cells of an exact (linear) sweep grid, refused above MAX_GRID_CELLS."""
    return _count(name, n_cells, 1, MAX_GRID_CELLS, "size limit")


# --- method domains -----------------------------------------------------------------------


def zone_time(params: Parameters, zone: str = "rising") -> float:
    """Duration of one pass through the contact zone: a/omega (rising), 2a/omega
    (symmetric), a = asin(w_d/R)."""
    a = math.asin(params.w_d / params.R)
    return (a if zone == "rising" else 2.0 * a) / params.omega


def check_method_domain(params: Parameters, method: str, zone: str = "rising") -> None:
    """Refuse a method outside the domain where it is known to be right.

    mdtm: gamma >= 0 (a softening spring can escape over its barrier, which one closed form
    per phase cannot represent); gamma <= MDTM_MAX_GAMMA; omega >= MDTM_MIN_OMEGA (see the
    constants). exact: gamma = 0. rk and taylor have no a-priori limit; a softening
    pluck that escapes is explained by :func:`integration_failure`.
    """
    if method == "exact":
        if params.gamma != 0.0:
            raise ParameterError("gamma", params.gamma, "must be 0 for method exact (every "
                                 "phase a sum of exponentials); use rk or taylor")
        return
    if method != "mdtm":
        return
    if params.gamma < 0:
        raise ParameterError("gamma", params.gamma, "must be >= 0 for method mdtm (a "
                             "softening spring can escape over its barrier 1/(4|gamma|), "
                             "which the closed form cannot represent); use rk or taylor")
    if params.gamma > MDTM_MAX_GAMMA:
        raise ParameterError("gamma", params.gamma, f"must be <= {MDTM_MAX_GAMMA:g} for "
                             "method mdtm (the single-stage closed form's energy is off by "
                             "~100 % already at gamma = 0.1); use rk or taylor")
    if params.omega < MDTM_MIN_OMEGA:
        raise ParameterError("omega", params.omega, f"must be >= {MDTM_MIN_OMEGA:g} for "
                             f"method mdtm (plucking speed R omega >= "
                             f"{params.R * MDTM_MIN_OMEGA:.6g} at R = {params.R:g}): slower "
                             "forcing is resolved poorly by the closed form; use rk or taylor")


def mdtm_needs_reference(params: Parameters) -> bool:
    """Does an mdtm result at these parameters need an a-posteriori check? Not at gamma = 0
    inside the box verified against rk (MDTM_VERIFIED), where it agrees to 5e-9."""
    outside = [k for k, (lo, hi) in MDTM_VERIFIED.items() if not lo <= getattr(params, k) <= hi]
    return params.gamma != 0.0 or bool(outside)


def judge_mdtm(result, ref_impulse, ref_harvested) -> dict:
    """The a-posteriori error estimate of an mdtm result: relative differences of its impulse
    and harvested energy from a taylor run (rtol MDTM_CHECK_RTOL) of the same case, made by
    the driver (None, None: no reference needed, see :func:`mdtm_needs_reference`).

    Stored in ``result.stats["mdtm_error_estimate"]``. Above MDTM_WARN_THRESHOLD it warns
    (:class:`MdtmAccuracyWarning`; the paper's Fig. 2 is mdtm at gamma = 0.01) or, at
    gamma = 0 where mdtm is claimed exact, refuses with a SimulationError."""
    if ref_impulse is None:
        est = {"impulse": None, "harvested_energy": None,
               "reference": "none: gamma = 0 inside mdtm's measured domain (agrees with rk "
                            "to 5e-9)", "threshold": MDTM_WARN_THRESHOLD}
        result.stats["mdtm_error_estimate"] = est
        return est
    p = result.params
    impulse = (float(result.revolutions["impulse"].sum()) if hasattr(result, "revolutions")
               else result.impulse)

    def rel(a, b):
        return abs(a - b) / max(abs(b), 1e-300) if b != 0 else abs(a)

    est = {"impulse": rel(impulse, ref_impulse),
           "harvested_energy": rel(result.harvested_energy, ref_harvested),
           "reference": f"taylor rtol {MDTM_CHECK_RTOL:g}",
           "threshold": MDTM_WARN_THRESHOLD}
    result.stats["mdtm_error_estimate"] = est
    worst = max(est["impulse"], est["harvested_energy"])
    if worst > MDTM_WARN_THRESHOLD and p.gamma == 0.0:  # claimed exact: refuse, never warn
        k = next(k for k, (lo, hi) in MDTM_VERIFIED.items() if not lo <= getattr(p, k) <= hi)
        lo, hi = MDTM_VERIFIED[k]
        raise SimulationError(f"{k}={getattr(p, k)!r}: outside the range {lo:g} <= {k} <= "
                              f"{hi:g} where mdtm was verified, and its result differs from "
                              f"taylor by {worst:.3g} (relative, above "
                              f"{MDTM_WARN_THRESHOLD:g}); use rk or taylor")
    if worst > MDTM_WARN_THRESHOLD:
        warnings.warn(f"mdtm at gamma = {p.gamma:g}: impulse and harvested energy differ from "
                      f"taylor by up to {worst:.3g} (relative), above {MDTM_WARN_THRESHOLD:g}; "
                      "the single-stage closed form drifts for gamma != 0 (use taylor for "
                      "accuracy)", MdtmAccuracyWarning, stacklevel=4)
    return est


# --- integrator failures in the user's terms ----------------------------------------------


def integration_failure(params: Parameters, status: str, t_end=None, rtol=None,
                        max_steps=None) -> str:
    """The message of a failed integration, naming the parameter that explains it."""
    if params.gamma < 0:
        x_b = 1.0 / math.sqrt(-params.gamma)
        e_b = 1.0 / (4.0 * -params.gamma)
        return (f"gamma={params.gamma!r}: the beam escaped over the softening barrier (the "
                f"potential x^2/2 + gamma x^4/4 peaks at |x| = {x_b:.4g} with energy "
                f"1/(4|gamma|) = {e_b:.4g}, and this pluck puts more energy in), so the "
                f"displacement diverges ({status}); use gamma >= 0 or a gentler pluck")
    if "steps" in status:
        return (f"t_end={t_end!r}: the run needs more than max_steps={max_steps} steps at "
                f"rtol={rtol!r} ({status}); shorten t_end or loosen rtol")
    _, contact = rates(params)
    name = max(contact, key=contact.get)
    if contact[name] > 1e3:  # stiff: the step the fastest mode needs is below round-off
        return (f"{name}={getattr(params, name)!r}: the model is too stiff here (fastest "
                f"rate {contact[name]:.3g} from {name}; {status})")
    return f"rtol={rtol!r}: integration stopped ({status}); loosen rtol or atol"


# --- the workflow config -------------------------------------------------------------------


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
    """workflow/schemas/config.schema.yaml of the source tree this package runs from."""
    return Path(__file__).resolve().parents[2] / "workflow" / "schemas" / "config.schema.yaml"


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
    _guard("single.n_samples", _count, "n_samples", single["n_samples"], 2, MAX_SAMPLES,
           "size limit")
    _guard("single.n_samples", _memory, "n_samples", single["n_samples"], single["n_samples"])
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
        _guard(f"{field}[0]", _span, "omega", omega, (revs + 1.5) * 2 * math.pi / omega)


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
