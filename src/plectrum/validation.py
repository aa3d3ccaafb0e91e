"""One validation layer for every entry point: library drivers, the CLI and the workflow.

Bad input must never become a wrong answer. This module holds, in one place:

* the solver tolerances each method accepts (`check_solver`);
* the size guard, applied before any compute (`check_single`, `check_periodic`,
  `check_sweep`): samples, revolutions, time span and a memory estimate, each refusal
  naming the field, its value and the limit;
* the domain of each method (`check_method_domain`): where ``mdtm`` is refused and why,
  and the a-posteriori error estimate it carries elsewhere (`judge_mdtm`);
* the explanation of an integrator failure in the user's terms (`integration_failure`),
  e.g. a softening spring (gamma < 0) whose pluck escapes over the barrier 1/(4|gamma|);
* the library's building blocks of the workflow config check (``check_count``,
  ``check_span``, ``check_memory``); the check itself, which knows the config's figures and
  studies, lives beside the workflow (``workflow/config_check.py``).

Numbers here are limits, not physics: the physics lives in the drivers.
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from .kernels.closedform import closed_form_accurate, min_overlap
from .options import CIRCUIT_SUPPORT, MODE_SUPPORT, circuit_methods
from .parameters import ParameterError, Parameters, SimulationError

__all__ = ["ATOL_RANGE", "BYTES_PER_CELL_PASS", "BYTES_PER_EVENT", "BYTES_PER_SAMPLE",
           "CLOSED_FORM_METHODS", "MAX_GRID_CELLS", "MAX_MEMORY_BYTES", "MAX_REVOLUTIONS",
           "MAX_SAMPLES", "MAX_SPAN", "MAX_STIFFNESS", "MAX_SWEEP_POINTS", "MDTM_CHECK_RTOL",
           "MDTM_MAX_GAMMA", "MDTM_MIN_OMEGA", "MDTM_VERIFIED", "MDTM_VERIFIED_OMEGA",
           "MDTM_VERIFIED_ZONE_TIME", "MDTM_WARN_THRESHOLD", "MdtmAccuracyWarning", "RTOL_RANGE",
           "check_cells", "check_closed_form", "check_count", "check_grid", "check_memory",
           "check_method_domain", "check_modes", "check_periodic", "check_single", "check_solver",
           "check_span",
           "check_stiffness", "check_sweep", "integration_failure", "judge_mdtm",
           "mdtm_needs_reference", "rates", "zone_time"]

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
# v_p = 1), 3e2 (rho = 1000); w_d below the measured 0.5: up to 9e-6 (w_d = 1e-3 at
# v_p = 5, kappa = 1000) inside the cancellation limit below. Inside the box at gamma = 0
# mdtm runs unchecked; outside it the a-posteriori estimate runs and refuses a result above
# MDTM_WARN_THRESHOLD.
MDTM_VERIFIED = {"kappa": (1.0, 1e3), "eta": (0.0, 1.0), "rho": (0.1, 30.0),
                 "theta_e": (1e-4, 10.0), "w_d": (0.5, math.inf)}
# Slow plucks and long zone passes: the Pade's rank decisions on the forcing poles +-i omega
# and on long chattering contacts differ between BLAS kernels (OPENBLAS_CORETYPE SkylakeX,
# Haswell, Prescott on one machine, gamma = 0, baseline otherwise, against rk at rtol 1e-12):
# at omega = 1e-3 ... 1.2e-3 errors of 1e-9 on one kernel family and 1e-4 on another; v_p =
# 0.6 with w_d = 30 (a 50-unit pass) 6e-8 / 5e-5 / 1.3e-3; v_p = 3 with w_d = 299.9 (150
# units) 1e-6 on all. With omega >= 5e-3 and a zone pass <= 50 time units every case was
# <= 2.5e-7 on all three (<= 3e-9 for passes <= 20). Outside, the a-posteriori check runs.
MDTM_VERIFIED_OMEGA = 5e-3
MDTM_VERIFIED_ZONE_TIME = 50.0
# Above this the single-stage form is meaningless (its energy error is ~100 % at 0.1).
MDTM_MAX_GAMMA = 1.0
# Above this relative difference from a taylor run (impulse or harvested energy) mdtm warns.
MDTM_WARN_THRESHOLD = 1e-3
MDTM_CHECK_RTOL = 1e-9  # the estimate's own error ~1e-8, far below the threshold


# --- the closed forms' cancellation limit (exact and mdtm) ---------------------------------

# The limit and its measurement are the kernels' (plectrum.kernels.closedform.MAX_CANCELLATION).
CLOSED_FORM_METHODS = ("exact", "mdtm")


def check_closed_form(params: Parameters, method: str) -> None:
    """Refuse exact or mdtm beyond the closed forms' cancellation limit (errors above ~1e-7,
    `plectrum.kernels.closedform.MAX_CANCELLATION`).

    Parameters
    ----------
    params : Parameters
        The model at its plucking speed [ND].
    method : str
        The method [ND]; only exact and mdtm are checked.

    Returns
    -------
    None
        Nothing [ND]; it returns only if the method may run.

    Raises
    ------
    ParameterError
        w_d below the smallest overlap the closed form resolves at this speed and kappa
        (`plectrum.kernels.closedform.min_overlap`), naming it.
    """
    v, k = params.plucking_speed, params.kappa
    if method in CLOSED_FORM_METHODS and not closed_form_accurate(v, k, params.w_d):
        raise ParameterError("w_d", params.w_d, f"must be >= "
                             f"{min_overlap(v, k):.3g} for method {method} at "
                             f"v_p = {v:.6g}, kappa = {k:.6g}: below, the closed form's "
                             "particular and free parts cancel to more than ~1e-7 relative; "
                             "use rk or taylor")


class MdtmAccuracyWarning(UserWarning):
    """mdtm's a-posteriori error estimate exceeds MDTM_WARN_THRESHOLD."""


def _range_error(name, value, lo, hi):
    raise ParameterError(name, value, f"must lie in [{lo:g}, {hi:g}]")


def check_solver(rtol, atol, method: str = "rk") -> tuple[float, float]:
    """rtol and atol as floats, refused outside the range ``method`` supports.

    Parameters
    ----------
    rtol : float
        Relative tolerance [ND]: `RTOL_RANGE` of the method, 1e-14 … 1e-3 for rk, 1e-16 …
        1e-3 for taylor (any other method: rk's range).
    atol : float
        Absolute tolerance [W, W/T, V] (per state component): `ATOL_RANGE`, 1e-18 … 1e-3.
    method : str, default "rk"
        The method [ND].

    Returns
    -------
    tuple of float
        (rtol [ND], atol [W, W/T, V]) as floats.

    Raises
    ------
    ParameterError
        A value that is not a finite real number or lies outside its range, naming it.
    """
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


def check_count(name, value, minimum: int, maximum: int, what: str) -> int:
    """A whole number in the range minimum … maximum; ``what`` says what the limit guards.

    Parameters
    ----------
    name : str
        The field, as the error names it [ND].
    value : int or float
        The value to check [ND]; a float must be whole (3.0 passes, a bool never).
    minimum, maximum : int
        The inclusive limits [ND].
    what : str
        What the maximum guards, quoted in its error [ND] (e.g. "size limit").

    Returns
    -------
    int
        The value as an int [ND].

    Raises
    ------
    ParameterError
        Not a finite whole number, or outside the limits.
    """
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


def check_memory(name, value, n_samples, revolutions=1):
    """Refuse a run whose arrays would need more than `MAX_MEMORY_BYTES` (2 GiB).

    The estimate: ``n_samples * BYTES_PER_SAMPLE + (revolutions + 1) * BYTES_PER_EVENT``
    bytes (the sample arrays and the series table, the event log reserved per pass).

    Parameters
    ----------
    name : str
        The field the error names [ND] (the one that sets the size).
    value : object
        Its value, quoted in the error [ND].
    n_samples : int or float
        Samples of the series [ND].
    revolutions : int, default 1
        Zone passes of the run [ND].

    Returns
    -------
    None
        Nothing [ND]; it returns only below the limit.

    Raises
    ------
    ParameterError
        The estimate exceeds the limit, naming ``name`` and the GiB asked for.
    """
    need = n_samples * BYTES_PER_SAMPLE + (revolutions + 1) * BYTES_PER_EVENT
    if need > MAX_MEMORY_BYTES:
        raise ParameterError(name, value, f"asks for {need / 1024**3:.3g} GiB of arrays, more "
                             f"than the limit {MAX_MEMORY_BYTES / 1024**3:g} GiB")


def check_span(name, value, span):
    """Refuse a run longer than `MAX_SPAN` (1e6 time units).

    Parameters
    ----------
    name : str
        The field the error names [ND].
    value : object
        Its value, quoted in the error [ND].
    span : float
        The run's time span [T].

    Returns
    -------
    None
        Nothing [ND]; it returns only within the limit.

    Raises
    ------
    ParameterError
        ``span`` above the limit.
    """
    if span > MAX_SPAN:
        raise ParameterError(name, value, f"makes the run span {span:.6g} time units, more "
                             f"than the limit {MAX_SPAN:g}")


def rates(params: Parameters) -> tuple[dict, dict]:
    """The model's fastest rates out of and in contact, per parameter: damping eta, circuit
    rho, coupling sqrt(theta_e), Duffing sqrt(3|gamma|) x at x ~ max(w_d, 1), contact
    sqrt(1 + kappa). The natural frequency 1 is not in them (`check_stiffness` adds it).

    Parameters
    ----------
    params : Parameters
        The model [ND].

    Returns
    -------
    free : dict
        Parameter name -> rate out of contact [1/T]: eta, rho, theta_e, gamma.
    contact : dict
        The same and kappa -> rate in contact [1/T].
    """
    free, contact = _rates({k: getattr(params, k) for k in _RATE_FIELDS})
    return {k: float(v) for k, v in free.items()}, {k: float(v) for k, v in contact.items()}


_RATE_FIELDS = ("eta", "rho", "theta_e", "gamma", "kappa", "w_d")


def _rates(v: dict) -> tuple[dict, dict]:
    """`rates` on a mapping of floats or of arrays (one value per cell): the one formula."""
    x = np.maximum(v["w_d"], 1.0)
    free = {"eta": v["eta"], "rho": v["rho"], "theta_e": np.sqrt(v["theta_e"]),
            "gamma": np.sqrt(3.0 * np.abs(v["gamma"])) * x}
    return free, {**free, "kappa": np.sqrt(1.0 + v["kappa"])}


def _stiff_cell(values: dict, span, contact_span):
    """The first model (of arrays, one value per cell) whose rate x time exceeds
    MAX_STIFFNESS, as (index, parameter with the fastest rate x time, cost, its rate), or
    None."""
    free, contact = _rates({k: np.atleast_1d(values[k]) for k in _RATE_FIELDS})
    span, contact_span = np.atleast_1d(span), np.atleast_1d(contact_span)
    cost = (np.maximum(1.0, np.max(np.stack(list(free.values())), axis=0)) * span
            + np.maximum(1.0, np.max(np.stack(list(contact.values())), axis=0)) * contact_span)
    bad = np.flatnonzero(~(cost <= MAX_STIFFNESS))
    if not bad.size:
        return None
    i = int(bad[0])
    name = max(contact, key=lambda k: contact[k][i] * (contact_span[i] + (span[i] if k in free
                                                                           else 0.0)))
    return i, name, float(cost[i]), float(contact[name][i])


def _stiffness_reason(cost: float, rate: float, name: str) -> str:
    return (f"makes the model too stiff to integrate: rate x time {cost:.3g} > "
            f"{MAX_STIFFNESS:g} (fastest rate {rate:.3g} from {name})")


def check_stiffness(params: Parameters, span: float, contact_span: float) -> None:
    """Refuse a model so stiff that no solver finishes: rate x time above MAX_STIFFNESS,
    naming the parameter with the fastest rate.

    The cost is max(1, free rates) x ``span`` + max(1, contact rates) x ``contact_span``
    (`rates`); the parameter named is the one whose rate times the time it acts is largest.

    Parameters
    ----------
    params : Parameters
        The model [ND].
    span : float
        The run's time span [T].
    contact_span : float
        The time the plectrum spends in the contact zone over the run [T].

    Returns
    -------
    None
        Nothing [ND]; it returns only if the cost is within `MAX_STIFFNESS` (1e7).

    Raises
    ------
    ParameterError
        The model is too stiff, naming the parameter with the fastest rate.
    """
    stiff = _stiff_cell({k: getattr(params, k) for k in _RATE_FIELDS}, span, contact_span)
    if stiff is not None:
        _, name, cost, rate = stiff
        raise ParameterError(name, getattr(params, name), _stiffness_reason(cost, rate, name))


CIRCUIT_METHODS = circuit_methods("single")  # the methods that run every interface circuit
_ENTRY_WHAT = {"single": "", "periodic": "", "batch": " in a batch of cells",
               "map": " in a design map"}


def check_circuit(circuit, method: str, entry: str = "single") -> None:
    """Refuse a method that does not run ``circuit`` at this kind of entry point
    (`plectrum.options.CIRCUIT_SUPPORT`, the one table of it): rk and taylor locate a
    circuit's events in their event loop, exact runs a closed form per circuit phase (gamma =
    0), mdtm solves the resistor's model only.

    Parameters
    ----------
    circuit : plectrum.circuits.Circuit or None
        The circuit [ND]; None: the resistor.
    method : str
        The method [ND].
    entry : {"single", "periodic", "batch", "map"}, default "single"
        The kind of entry point [ND].

    Returns
    -------
    None
        Nothing [ND]; it returns only if the method runs the circuit there.

    Raises
    ------
    ParameterError
        The method solves the resistor's model only there (naming ``method`` and the
        methods that run the circuit).
    """
    if circuit is None or circuit.is_resistor:
        return
    if CIRCUIT_SUPPORT[entry].get(method) != "any":
        ok = circuit_methods(entry)
        raise ParameterError("method", method, f"solves the resistor's model only"
                             f"{_ENTRY_WHAT[entry]}; the {circuit.name} circuit runs with "
                             f"method {', '.join(ok[:-1])} or {ok[-1]}")


def check_modes(modes, method: str, circuit=None, span: float | None = None) -> None:
    """Refuse higher modes (`plectrum.modes`) where they do not run: a method of the
    one-mode model only, a circuit other than the resistor (`options.MODE_SUPPORT`), or
    (given the run's span) a highest mode so fast that rate x time exceeds MAX_STIFFNESS.

    Parameters
    ----------
    modes : plectrum.modes.Modes or None
        The beam's higher modes [ND]; None or one mode: the paper's model, always runs.
    method : str
        The method [ND].
    circuit : plectrum.circuits.Circuit, optional
        The circuit [ND]; None: the resistor.
    span : float, optional
        The run's time span [T].

    Returns
    -------
    None
        Nothing [ND]; it returns only if the run can take the modes.

    Raises
    ------
    ParameterError
        Naming ``modes``.
    """
    from .modes import Modes

    if modes is None:
        return
    if not isinstance(modes, Modes):
        raise ParameterError("modes", modes, "must be a plectrum.modes.Modes (or None)")
    n = modes.n_modes
    if n == 1:
        return
    if method not in MODE_SUPPORT:
        ok = sorted(MODE_SUPPORT)
        raise ParameterError("modes", n, f"method {method} solves the one-mode model (eq. 6) "
                             f"only; more than one mode runs with method {' or '.join(ok)}")
    if circuit is not None and not circuit.is_resistor and MODE_SUPPORT[method] != "any":
        raise ParameterError("modes", n, f"more than one mode runs with the resistor only: "
                             f"the {circuit.name} circuit's law is written for mode 1's charge")
    if span is not None and modes.omega[-1] * float(span) > MAX_STIFFNESS:
        raise ParameterError("modes", n, _stiffness_reason(modes.omega[-1] * float(span),
                                                           modes.omega[-1], "modes"))


def check_single(params: Parameters, method: str, t_end, n_samples, rtol, atol) -> None:
    """Everything a single pluck needs checked before it runs (``params`` at its speed).

    t_end within `MAX_SPAN`, n_samples within 2 … `MAX_SAMPLES` and `check_memory`, the
    tolerances of rk and taylor (`check_solver`), `check_stiffness` and
    `check_method_domain` (rising zone).

    Parameters
    ----------
    params : Parameters
        The model at the pluck's speed [ND].
    method : str
        The method [ND].
    t_end : float
        End of the run [T].
    n_samples : int
        Samples of the series [ND].
    rtol, atol : float
        Tolerances [ND] (relative) and [W, W/T, V] (absolute); checked for rk and taylor.

    Returns
    -------
    None
        Nothing [ND]; it returns only if the run may start.

    Raises
    ------
    ParameterError
        The first check that fails, naming its field, value and limit.
    """
    t_end = _real("t_end", t_end)
    if t_end > MAX_SPAN:
        raise ParameterError("t_end", t_end, f"must be <= {MAX_SPAN:g} (size limit)")
    n = check_count("n_samples", n_samples, 2, MAX_SAMPLES, "size limit")
    check_memory("n_samples", n_samples, n)
    if method in RTOL_RANGE:
        check_solver(rtol, atol, method)
    check_stiffness(params, max(t_end, 0.0), zone_time(params))
    check_method_domain(params, method, "rising")


def check_periodic(params: Parameters, method: str, revolutions, zone, t_end, dt_sample,
                   rtol, atol) -> None:
    """Everything a periodic run needs checked before it runs, zone passes included.

    revolutions (zone passes) within 1 … `MAX_REVOLUTIONS`; the span (t_end, or without it
    (revolutions + 1.5) pass periods 2 pi / (N omega), an upper bound of the default end)
    within `MAX_SPAN`;
    dt_sample > 0 with at most `MAX_SAMPLES` samples and `check_memory`; the tolerances of
    rk and taylor; `check_stiffness` and `check_method_domain`.

    Parameters
    ----------
    params : Parameters
        The model at its rotation rate [ND].
    method : str
        The method [ND].
    revolutions : int
        Zone passes [ND].
    zone : str
        The contact zone [ND]: "rising" or "symmetric".
    t_end : float or None
        End of the run [T]; None: the driver's default.
    dt_sample : float
        Sample step [T].
    rtol, atol : float
        Tolerances [ND] (relative) and [W, W/T, V] (absolute); checked for rk and taylor.

    Returns
    -------
    None
        Nothing [ND]; it returns only if the run may start.

    Raises
    ------
    ParameterError
        The first check that fails, naming its field (omega for a default span too long),
        value and limit.
    """
    n = check_count("revolutions", revolutions, 1, MAX_REVOLUTIONS, "size limit")
    # the run ends half a pass period after the last pass (or at t_end): at most n + 1.5
    # pass periods (a pass every 2 pi / (N omega) with N plectra)
    if t_end is None:
        span = (n + 1.5) * params.pass_period
        if span > MAX_SPAN:
            raise ParameterError("omega", params.omega, f"with revolutions={n} makes the run "
                                 f"span {span:.6g} time units, more than the limit {MAX_SPAN:g}")
    else:
        span = _real("t_end", t_end)
        check_span("t_end", t_end, span)
    dt = _real("dt_sample", dt_sample)
    if dt <= 0:
        raise ParameterError("dt_sample", dt_sample, "must be > 0")
    n_samples = span / dt + 2
    if n_samples > MAX_SAMPLES:
        raise ParameterError("dt_sample", dt_sample, f"gives {n_samples:.3g} samples over "
                             f"{span:.6g} time units, more than the limit {MAX_SAMPLES}")
    check_memory("dt_sample", dt_sample, n_samples, n)
    if method in RTOL_RANGE:
        check_solver(rtol, atol, method)
    check_stiffness(params, max(span, 0.0), min(n * zone_time(params, zone), max(span, 0.0)))
    check_method_domain(params, method, zone)


BYTES_PER_CELL_PASS = 8 * 16  # a cell's per-pass row (PASS_COLUMNS, with room to spare)


def check_cells(values: dict, revolutions, zone: str = "rising") -> int:
    """Everything `check_periodic` checks of a run's size and stiffness, for every cell of a
    batch at once (`plectrum.periodic_cells`), before any cell runs.

    revolutions a whole number within 1 … `MAX_REVOLUTIONS`; the per-pass tables within
    `MAX_MEMORY_BYTES`; each cell's span, (revolutions + 1.5) pass periods 2 pi / (N omega),
    within `MAX_SPAN`; each cell's rate x time within `MAX_STIFFNESS` (`check_stiffness`'s
    rule, on arrays).

    Parameters
    ----------
    values : dict of str to numpy.ndarray
        Every field of `Parameters` -> (n_cells,) arrays, already valid field by field
        (`plectrum.parameters.check_fields`) [W, 1/T, rad, ND].
    revolutions : int
        Zone passes per cell [ND].
    zone : str, default "rising"
        The contact zone [ND]: "rising" or "symmetric".

    Returns
    -------
    int
        ``revolutions`` as an int [ND].

    Raises
    ------
    ParameterError
        The first check that fails, naming its field, the value, the limit and (for a
        cell's span or stiffness) the cell's index.
    """
    n = check_count("revolutions", revolutions, 1, MAX_REVOLUTIONS, "size limit")
    n_cells = int(np.size(values["omega"]))
    need = n_cells * n * BYTES_PER_CELL_PASS
    if need > MAX_MEMORY_BYTES:
        raise ParameterError("revolutions", n, f"with {n_cells} cells asks for "
                             f"{need / 1024**3:.3g} GiB of per-pass tables, more than the "
                             f"limit {MAX_MEMORY_BYTES / 1024**3:g} GiB")
    omega = values["omega"]
    span = (n + 1.5) * 2.0 * math.pi / (values["n_plectra"] * omega)
    bad = np.flatnonzero(~(span <= MAX_SPAN))
    if bad.size:
        i = int(bad[0])
        raise ParameterError("omega", float(omega[i]), f"with revolutions={n} makes the run "
                             f"span {span[i]:.6g} time units, more than the limit "
                             f"{MAX_SPAN:g}", cell=i)
    angle = np.arcsin(values["w_d"] / values["R"])
    passing = (angle if zone == "rising" else 2.0 * angle) / omega
    stiff = _stiff_cell(values, span, np.minimum(n * passing, span))
    if stiff is not None:
        i, name, cost, rate = stiff
        raise ParameterError(name, float(values[name][i]), _stiffness_reason(cost, rate, name),
                             cell=i)
    return n


def check_sweep(n_points, name: str = "sweep") -> int:
    """A sweep's number of plucks, refused above MAX_SWEEP_POINTS.

    Parameters
    ----------
    n_points : int
        Plucks of the sweep [ND].
    name : str, default "sweep"
        The field the error names [ND].

    Returns
    -------
    int
        ``n_points`` as an int [ND].

    Raises
    ------
    ParameterError
        Not a whole number in 1 … `MAX_SWEEP_POINTS` (100 000).
    """
    return check_count(name, n_points, 1, MAX_SWEEP_POINTS, "size limit, ~1 ms per pluck")


def check_grid(n_cells, name: str = "grid") -> int:
    """Cells of an exact (linear) sweep grid, refused above MAX_GRID_CELLS.

    Parameters
    ----------
    n_cells : int
        Cells of the grid [ND].
    name : str, default "grid"
        The field the error names [ND].

    Returns
    -------
    int
        ``n_cells`` as an int [ND].

    Raises
    ------
    ParameterError
        Not a whole number in 1 … `MAX_GRID_CELLS` (10 000 000).
    """
    return check_count(name, n_cells, 1, MAX_GRID_CELLS, "size limit")


# --- method domains -----------------------------------------------------------------------


def zone_time(params: Parameters, zone: str = "rising") -> float:
    """Duration of one pass through the contact zone: a/omega (rising), 2a/omega
    (symmetric), a = asin(w_d/R).

    Parameters
    ----------
    params : Parameters
        The model [ND].
    zone : str, default "rising"
        The contact zone [ND]; any value other than "rising" counts as symmetric.

    Returns
    -------
    float
        The pass's duration [T].
    """
    a = math.asin(params.w_d / params.R)
    return (a if zone == "rising" else 2.0 * a) / params.omega


def check_method_domain(params: Parameters, method: str, zone: str = "rising") -> None:
    """Refuse a method outside the domain where it is known to be right.

    mdtm: gamma >= 0 (a softening spring can escape over its barrier, which one closed form
    per phase cannot represent); gamma <= MDTM_MAX_GAMMA; omega >= MDTM_MIN_OMEGA (see the
    constants); one plectrum (n_plectra = 1). exact: gamma = 0. Both: the cancellation limit
    (`check_closed_form`). rk and taylor have no a-priori limit; a softening pluck that
    escapes is explained by `integration_failure`.

    Parameters
    ----------
    params : Parameters
        The model at its speed [ND].
    method : str
        The method [ND].
    zone : str, default "rising"
        The contact zone [ND] (no check depends on it at present).

    Returns
    -------
    None
        Nothing [ND]; it returns only inside the method's domain.

    Raises
    ------
    ParameterError
        Outside the domain, naming the parameter (w_d, gamma, n_plectra or omega) and the
        methods to use instead.
    """
    check_closed_form(params, method)
    if method == "exact":
        if params.gamma != 0.0:
            raise ParameterError("gamma", params.gamma, "must be 0 for method exact (every "
                                 "phase a sum of exponentials); use rk or taylor")
        return
    if method != "mdtm":
        return
    if params.n_plectra != 1:
        raise ParameterError("n_plectra", params.n_plectra, "must be 1 for method mdtm (the "
                             "paper's one-plectrum model); use exact, rk or taylor")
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


def mdtm_needs_reference(params: Parameters, zone: str = "rising") -> bool:
    """Does an mdtm result at these parameters need an a-posteriori check? Not at gamma = 0
    inside the box verified against rk on three BLAS kernel families (MDTM_VERIFIED, omega
    >= MDTM_VERIFIED_OMEGA, a zone pass no longer than MDTM_VERIFIED_ZONE_TIME), where it
    agrees to <= 3e-7.

    Parameters
    ----------
    params : Parameters
        The model [ND].
    zone : str, default "rising"
        The contact zone [ND] (sets the pass's duration, `zone_time`).

    Returns
    -------
    bool
        True [ND] if gamma != 0, a field of `MDTM_VERIFIED` lies outside its range, omega <
        `MDTM_VERIFIED_OMEGA` or a pass lasts longer than `MDTM_VERIFIED_ZONE_TIME` [T].
    """
    return params.gamma != 0.0 or _unverified(params, zone) is not None


def _unverified(p: Parameters, zone: str) -> str | None:
    """Which part of mdtm's verified box p leaves, in words naming the field (None inside
    it): a field of MDTM_VERIFIED out of range, omega below MDTM_VERIFIED_OMEGA, or a zone
    pass longer than MDTM_VERIFIED_ZONE_TIME."""
    for k, (lo, hi) in MDTM_VERIFIED.items():
        if not lo <= getattr(p, k) <= hi:
            return f"{k}={getattr(p, k)!r}: outside the range {lo:g} <= {k} <= {hi:g}"
    if p.omega < MDTM_VERIFIED_OMEGA:
        return f"omega={p.omega!r}: below {MDTM_VERIFIED_OMEGA:g}"
    if zone_time(p, zone) > MDTM_VERIFIED_ZONE_TIME:
        return (f"w_d={p.w_d!r}: a zone pass of {zone_time(p, zone):.3g} time units, longer "
                f"than {MDTM_VERIFIED_ZONE_TIME:g}")
    return None


def judge_mdtm(result, ref_impulse, ref_harvested) -> dict:
    """The a-posteriori error estimate of an mdtm result: relative differences of its impulse
    and harvested energy from a taylor run (rtol MDTM_CHECK_RTOL) of the same case, made by
    the driver (None, None: no reference needed, see `mdtm_needs_reference`).

    Stored in ``result.stats["mdtm_error_estimate"]``. Above MDTM_WARN_THRESHOLD it warns
    (`MdtmAccuracyWarning`; the paper's Fig. 2 is mdtm at gamma = 0.01) or, at
    gamma = 0 where mdtm is claimed exact, refuses with a SimulationError.

    Parameters
    ----------
    result : SinglePluck or PeriodicPluck
        The mdtm result [ND]; its ``stats`` gets the estimate.
    ref_impulse : float or None
        The reference's impulse [W/T] (a periodic run: summed over its passes); None: no
        reference.
    ref_harvested : float or None
        The reference's harvested energy [E].

    Returns
    -------
    dict
        The estimate [ND]: ``impulse`` and ``harvested_energy``, relative differences (None
        without a reference), ``reference`` (what it was compared with) and ``threshold``.

    Raises
    ------
    SimulationError
        At gamma = 0, a difference above `MDTM_WARN_THRESHOLD`.

    Warns
    -----
    MdtmAccuracyWarning
        At gamma != 0, a difference above `MDTM_WARN_THRESHOLD`.
    """
    if ref_impulse is None:
        est = {"impulse": None, "harvested_energy": None,
               "reference": "none: gamma = 0 inside mdtm's measured domain (agrees with rk "
                            "to 3e-7 on three BLAS kernel families)",
               "threshold": MDTM_WARN_THRESHOLD}
        result.stats["mdtm_error_estimate"] = est
        return est
    p = result.params
    impulse = (float(result.passes["impulse"].sum()) if hasattr(result, "passes")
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
        where = _unverified(p, getattr(result, "zone", "rising")) or "inside the box"
        raise SimulationError(f"{where} where mdtm "
                              f"was verified, and its result differs from taylor by "
                              f"{worst:.3g} (relative, above {MDTM_WARN_THRESHOLD:g}); use rk "
                              "or taylor")
    if worst > MDTM_WARN_THRESHOLD:
        warnings.warn(f"mdtm at gamma = {p.gamma:g}: impulse and harvested energy differ from "
                      f"taylor by up to {worst:.3g} (relative), above {MDTM_WARN_THRESHOLD:g}; "
                      "the single-stage closed form drifts for gamma != 0 (use taylor for "
                      "accuracy)", MdtmAccuracyWarning, stacklevel=4)
    return est


# --- integrator failures in the user's terms ----------------------------------------------


def integration_failure(params: Parameters, status: str, t_end=None, rtol=None,
                        max_steps=None) -> str:
    """The message of a failed integration, naming the parameter that explains it.

    In order: gamma < 0 (an escape over the softening barrier), a step limit (``"steps"``
    in ``status``: t_end), a stiff model (a contact rate above 1e3: that parameter), else
    rtol.

    Parameters
    ----------
    params : Parameters
        The model that failed [ND].
    status : str
        The engine's status message [ND] (``engine.STATUS_MESSAGES``).
    t_end : float, optional
        End of the run [T], quoted for a step limit.
    rtol : float, optional
        Relative tolerance [ND], quoted.
    max_steps : int, optional
        The step limit [ND], quoted.

    Returns
    -------
    str
        The message [ND], ``"name=value: ..."`` so the CLI can lead with the option.
    """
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
