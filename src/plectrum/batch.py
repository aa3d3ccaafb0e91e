"""Periodic plucking of many parameter sets in one numba call: what design maps need.

`periodic_cells` (and `periodic_batch`, its form for cells (omega_c, w_d_c)) runs cells from
rest for ``revolutions`` passes, exactly as `plectrum.periodic_pluck` does for one (same pass
times, same end time, the same kernels), and returns per-pass and per-cell summaries, no
series. With method auto, gamma = 0 uses the exact method (`plectrum.kernels.exact`) where its
closed form is accurate, any other cell the Taylor stepper. Cells run on numba's threads
(`plectrum.kernels.workspace.over_cells`); each is computed alone, so results do not depend on
the number of threads.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from numba import njit

from . import circuits
from .kernels import engine
from .kernels.circuit import CS_FIELDS, EVENTS_PER_TIME, is_resistor
from .kernels.closedform import closed_form_accurate, min_overlap
from .kernels.columns import EV_X, N_EVENT_COLS, N_SAMPLE_COLS, S_X
from .kernels.contact import check_zone, pass_times, run_horizon, zone_angle
from .kernels.exact import System, exact_kernel, system
from .kernels.exact_circuit import CircuitSystems, circuit_systems
from .kernels.exact_circuit import run_kernel as exact_circuit_kernel
from .kernels.metrics import max_abs_sampled
from .kernels.model import I_LOAD, I_WORK, N_STATE
from .kernels.passes import PASS_COLUMNS, pass_table
from .kernels.steppers import TAYLOR
from .kernels.workspace import CELLS, over_cells
from .parameters import (
    P_MODES,
    P_NPLECTRA,
    P_OMEGA,
    P_PHI0,
    P_R,
    ParameterError,
    Parameters,
    check_fields,
    kernel_rows,
)
from .validation import check_cells, check_circuit, check_modes

__all__ = ["BATCH_METHODS", "PER_CELL", "PER_PASS", "cell_arrays", "check_batch",
           "periodic_batch", "periodic_cells"]

BATCH_METHODS = ("auto", "exact", "taylor")
PER_PASS = PASS_COLUMNS  # the per-pass table of every driver (plectrum.kernels.passes)
PER_CELL = ("beam_work", "plectrum_work", "harvested_energy", "max_displacement", "t_end", "ok",
            "max_clamp_curvature")
(PC_BEAM_WORK, PC_PLECTRUM_WORK, PC_HARVESTED, PC_MAX_X, PC_T_END, PC_OK,
 PC_MAX_CURV) = range(len(PER_CELL))
EVENTS_PER_PASS = 16  # event rows per pass (2 zone + 2 per contact episode); more -> ok = 0


@njit(cache=True)
def _cell_passes(p, w_d, symmetric, revolutions):
    entries, exits = np.empty(revolutions), np.empty(revolutions)
    n = p[P_NPLECTRA]
    pass_times(p[P_OMEGA], p[P_PHI0], zone_angle(w_d, p[P_R]), symmetric, 0.0, entries, exits,
               n)
    return entries, exits, run_horizon(exits[-1], p[P_OMEGA], n)


@njit(**CELLS)
def _exact_cells(start, step, P, w_d, sys_index, A_c, lam, Vc, Vc_inv, mu, Vf, Vf_inv, w_c,
                 w_f, symmetric, revolutions, per_pass, per_cell):
    """Cells start, start + step, ... by the exact method (workspace.over_cells)."""
    for c in range(start, P.shape[0], step):
        k = sys_index[c]
        sys = System(A_c[k], lam[k], Vc[k], Vc_inv[k], mu[k], Vf[k], Vf_inv[k], w_c[k], w_f[k])
        p = P[c].copy()
        entries, exits, t_end = _cell_passes(p, w_d[c], symmetric, revolutions)
        events = np.empty((EVENTS_PER_PASS * (revolutions + 1), N_EVENT_COLS))
        n_ev, final, x_max = exact_kernel(p, sys, entries, exits, t_end, np.zeros(0),
                                          np.zeros((0, N_SAMPLE_COLS)), events,
                                          bool(True), bool(False))  # noqa: UP018 - not literals
        _finish_cell(events, n_ev, final, x_max, x_max, t_end, p, per_pass[c], per_cell[c])


@njit(**CELLS)
def _exact_circuit_cells(start, step, P, w_d, sys_index, lam, V, V_inv, w, A, n_terms, circ,
                         symmetric, revolutions, dt_sample, per_pass, per_cell):
    """Cells start, start + step, ... by the exact method with the circuit array ``circ``
    (`plectrum.kernels.exact_circuit.run_kernel`, a closed form per circuit phase), x
    sampled every ``dt_sample`` > 0 for max |x| as `_taylor_cells` does."""
    for c in range(start, P.shape[0], step):
        k = sys_index[c]
        sys = CircuitSystems(lam[k], V[k], V_inv[k], w[k], A[k], n_terms[k])
        p = P[c].copy()
        entries, exits, t_end = _cell_passes(p, w_d[c], symmetric, revolutions)
        rows = EVENTS_PER_PASS + int(EVENTS_PER_TIME * 2.0 * np.pi /
                                     (p[P_OMEGA] * p[P_NPLECTRA]))
        events = np.empty((rows * (revolutions + 1), N_EVENT_COLS))
        final = np.empty(N_STATE)
        c_out = np.zeros(len(CS_FIELDS))
        t_s = _sample_times(t_end, dt_sample) if dt_sample > 0.0 else np.zeros(0)
        samples = np.full((t_s.shape[0], N_SAMPLE_COLS), np.nan)
        n_ev = exact_circuit_kernel(p, circ, sys, entries, exits, t_end, t_s, samples, events,
                                    final, c_out)
        x_max = np.nan
        if dt_sample > 0.0 and n_ev <= events.shape[0]:
            x_max = max_abs_sampled(t_s, samples[:, S_X], events[:n_ev, EV_X])
        _finish_cell(events, n_ev, final, x_max, x_max, t_end, p, per_pass[c], per_cell[c])


@njit(cache=True)
def _sample_times(t_end, dt_sample):
    """periodic_pluck's sample times: every dt_sample from 0, and t_end itself."""
    n = int(np.floor(t_end / dt_sample + 1e-9)) + 1
    t = np.linspace(0.0, dt_sample * (n - 1), n)
    if t[-1] < t_end:
        t = np.append(t, t_end)
    return t


@njit(**CELLS)
def _taylor_cells(start, step, P, w_d, symmetric, revolutions, opts, circ, dt_sample,
                  n_state, per_pass, per_cell):
    """Cells start, start + step, ... by the Taylor stepper (workspace.over_cells), the piezo
    loaded by the circuit array ``circ`` (plectrum.circuits.circuit_array). ``dt_sample`` > 0
    samples x as periodic_pluck does and fills max |x| (kernels.metrics.max_abs_sampled).
    A state of ``n_state`` > N_STATE entries: the beam's higher modes (P's rows carry them,
    `plectrum.modes`), and the event loop's clamp-curvature peak fills max_clamp_curvature."""
    extra = n_state - N_STATE
    for c in range(start, P.shape[0], step):
        p = P[c].copy()
        entries, exits, t_end = _cell_passes(p, w_d[c], symmetric, revolutions)
        rows = EVENTS_PER_PASS
        if not is_resistor(circ):  # a circuit's events: a few per half period of the beam
            rows += int(EVENTS_PER_TIME * 2.0 * np.pi / (p[P_OMEGA] * p[P_NPLECTRA]))
        events = np.empty((rows * (revolutions + 1), N_EVENT_COLS + extra))
        tracking = p.shape[0] > P_MODES
        final = np.full(n_state + (1 if tracking else 0), np.nan)
        c_out = np.empty(len(CS_FIELDS))
        t_s = _sample_times(t_end, dt_sample) if dt_sample > 0.0 else np.zeros(0)
        samples = np.full((t_s.shape[0], N_SAMPLE_COLS + extra), np.nan)
        status, n_ev, _, _ = engine.run_with(TAYLOR, opts, p, circ, np.zeros(n_state), 0.0,
                                             t_end, entries, exits, t_s, samples, events,
                                             final, c_out)
        x_max = np.nan
        if status != engine.STATUS_OK:
            n_ev = events.shape[0] + 1  # flags the cell
        elif dt_sample > 0.0 and n_ev <= events.shape[0]:
            x_max = max_abs_sampled(t_s, samples[:, S_X], events[:n_ev, EV_X])
        curv = final[n_state] if tracking else x_max
        _finish_cell(events, n_ev, final, x_max, curv, t_end, p, per_pass[c], per_cell[c])


@njit(cache=True)
def _finish_cell(events, n_ev, final, x_max, curv, t_end, p, per_pass, per_cell):
    per_cell[:] = np.nan
    per_cell[PC_BEAM_WORK] = final[I_WORK]
    per_cell[PC_HARVESTED] = final[I_LOAD]
    per_cell[PC_MAX_X] = x_max
    per_cell[PC_MAX_CURV] = curv
    per_cell[PC_T_END] = t_end
    per_cell[PC_OK] = 1.0 if n_ev <= events.shape[0] else 0.0
    if per_cell[PC_OK] == 1.0:
        per_cell[PC_PLECTRUM_WORK] = final[I_WORK] + pass_table(events, n_ev, final, p,
                                                                 per_pass)
    else:
        per_pass[:, :] = np.nan


def periodic_batch(base: Parameters, omega, w_d, revolutions: int = 30, zone: str = "rising",
                   method: str = "auto", rtol: float = 1e-10, atol: float = 1e-12,
                   circuit=None, modes=None) -> dict:
    """Periodic plucking from rest for every cell (omega[c], w_d[c]) at the base's other
    parameters: `periodic_cells` with those two fields.

    Parameters
    ----------
    base : Parameters
        The model [ND]; its omega and w_d are replaced per cell.
    omega : array_like of float
        Rotation rate of each cell [1/T] (flattened; its length is the number of cells).
    w_d : float or array_like of float
        Overlap [W], a scalar or one per cell (broadcast to ``omega``'s shape).
    revolutions : int, default 30
        Zone passes per cell [ND].
    zone : {"rising", "symmetric"}
        The contact zone [ND].
    method : {"auto", "exact", "taylor"}
        The solver [ND], as for `periodic_cells`.
    rtol, atol : float
        Tolerances of taylor cells [ND] (relative) and [W, W/T, V] (absolute).
    circuit : plectrum.circuits.Circuit, optional
        What the piezo feeds in every cell [ND]; default the resistor ``base.rho``.
    modes : plectrum.modes.Modes, optional
        The beam's higher modes in every cell [ND], as for `periodic_cells`.

    Returns
    -------
    dict
        As for `periodic_cells` [ND]: per-cell arrays [E, W, T], ``method`` and
        ``passes`` [ND, T, W/T, E].

    Raises
    ------
    ParameterError
        As for `periodic_cells`.
    """
    omega = np.ravel(np.asarray(omega, dtype=float))
    return periodic_cells(base, {"omega": omega, "w_d": np.broadcast_to(w_d, omega.shape)},
                          revolutions, zone, method, rtol, atol, circuit=circuit, modes=modes)


def _cell_rows(base: Parameters, cells: dict, n: int):
    """The cells' fields (name -> (n,) arrays), checked by the rules of `Parameters`
    (`plectrum.parameters.check_fields`: a cell is accepted exactly when its Parameters would
    be), and their kernel rows (n x kernel width)."""
    base_values = base.as_dict()
    unknown = set(cells) - set(base_values)
    if unknown:
        name = sorted(unknown, key=str)[0]
        raise ParameterError(name, cells[name], "is not a model parameter")
    fields = {name: np.broadcast_to(v, (n,)) for name, v in cells.items()}
    values = {name: np.full(n, float(value)) for name, value in base_values.items()}
    values.update(fields)
    values = check_fields(values)  # finiteness included: names the field and its first bad value
    return values, kernel_rows(values)


def cell_arrays(cells) -> tuple[dict, int]:
    """The cells of a batch as float arrays, one value per cell, and their number.

    Parameters
    ----------
    cells : mapping
        Field names -> real scalars or 1-D arrays of one length (scalars and length-1
        arrays broadcast), in the fields' units [W, 1/T, rad, ND].

    Returns
    -------
    arrays : dict of str to numpy.ndarray
        Each field as a read-only (n,) float64 array [W, 1/T, rad, ND].
    n : int
        The number of cells [ND] (1 if every value is a scalar).

    Raises
    ------
    ParameterError
        ``cells`` not a mapping, a value that is not real numbers, an array of more than
        one dimension, an empty one, or arrays of different lengths (naming the field).
    """
    if not isinstance(cells, Mapping):
        raise ParameterError("cells", type(cells).__name__, "must be a mapping of field names "
                             "to arrays (e.g. {'omega': [0.05, 0.1]})")
    arrays, n, longest = {}, None, None
    for name, v in cells.items():
        if isinstance(v, bool | str | bytes) or (isinstance(v, np.ndarray) and v.dtype.kind
                                                  not in "biuf"):
            raise ParameterError(name, v, "must be real numbers (a scalar or a 1-D array)")
        try:
            a = np.asarray(v, dtype=float)
        except (TypeError, ValueError):
            raise ParameterError(name, v, "must be real numbers (a scalar or a 1-D array)"
                                 ) from None
        if a.ndim > 1:
            raise ParameterError(name, f"array of shape {a.shape}", "must be a scalar or a "
                                 "1-D array (one value per cell)")
        if a.ndim == 1 and a.size == 0:
            raise ParameterError(name, "[]", "must hold at least one cell")
        if a.size > 1:
            if n is not None and a.size != n:
                raise ParameterError(name, f"{a.size} values", f"must have one value per "
                                     f"cell, as {longest} has ({n})")
            n, longest = a.size, longest or name
        arrays[name] = a
    n = 1 if n is None else n
    return {k: np.broadcast_to(a.ravel(), (n,)) for k, a in arrays.items()}, n


def check_batch(base: Parameters, cells, revolutions, zone: str = "rising"):
    """What `periodic_cells` checks before any cell runs, for drivers that run cells their
    own way (`plectrum.design.maps.simulate_cells`): the cells (`cell_arrays`), each cell's
    fields (the rules of `Parameters`) and `plectrum.validation.check_cells`.

    Parameters
    ----------
    base : Parameters
        The model [ND]; the cells change some of its fields.
    cells : mapping
        As for `cell_arrays` [W, 1/T, rad, ND].
    revolutions : int
        Zone passes per cell [ND].
    zone : str, default "rising"
        The contact zone [ND].

    Returns
    -------
    arrays : dict of str to numpy.ndarray
        The cells' given fields, (n,) each [W, 1/T, rad, ND].
    n : int
        The number of cells [ND].
    revolutions : int
        ``revolutions`` as an int [ND].

    Raises
    ------
    ParameterError
        The first check that fails, naming the field (and the cell).
    """
    arrays, n = cell_arrays(cells)
    values, _ = _cell_rows(base, arrays, n)
    return arrays, n, check_cells(values, revolutions, check_zone(zone))


def _cell(base: Parameters, values: dict, i: int) -> Parameters:
    """Cell i as a Parameters (for the few cells a message or an eigensystem needs)."""
    return base.replace(**{k: float(v[i]) for k, v in values.items()})


def _systems(base, values, cells, circuit):
    """The eigensystems of the distinct (eta, kappa, rho, theta_e) among the given cells
    (gamma = 0), stacked, and each cell's index into them: the resistor's
    (`plectrum.kernels.exact.system`) or, for another circuit, its four phase systems
    (`plectrum.kernels.exact_circuit.circuit_systems`)."""
    keys = np.column_stack([values[f][cells] for f in ("eta", "kappa", "rho", "theta_e")])
    _, first, index = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    if circuit.is_resistor:
        build, fields = system, System._fields
    else:
        build, fields = (lambda p: circuit_systems(p, circuit)), CircuitSystems._fields
    systems = [build(_cell(base, values, int(cells[i]))) for i in first]
    stacked = [np.ascontiguousarray(np.stack([getattr(sy, f) for sy in systems]))
               for f in fields] if systems else None
    return index.ravel().astype(np.int64), stacked


def periodic_cells(base: Parameters, cells: dict, revolutions: int = 30, zone: str = "rising",
                   method: str = "auto", rtol: float = 1e-10, atol: float = 1e-12,
                   circuit=None, dt_sample: float = 0.0, modes=None) -> dict:
    """Periodic plucking from rest for many parameter sets in one numba call.

    Cell c is ``base`` with the fields of ``cells`` set to their c-th values, run for
    ``revolutions`` passes exactly as `plectrum.periodic_pluck` does; cells run on
    numba's threads, each alone (results do not depend on the thread count).

    Parameters
    ----------
    base : Parameters
        The model [ND].
    cells : dict
        Names of `Parameters` -> arrays of one length (scalars broadcast), in the
        fields' units [W, 1/T, rad, ND].
    revolutions : int, default 30
        Zone passes per cell [ND].
    zone : {"rising", "symmetric"}
        The contact zone [ND].
    method : {"auto", "exact", "taylor"}
        The solver [ND]; ``auto``: exact where gamma = 0 and the closed form is accurate
        (`plectrum.kernels.closedform.MAX_CANCELLATION`), taylor elsewhere.
    rtol, atol : float
        Tolerances of taylor cells [ND] (relative) and [W, W/T, V] (absolute).
    circuit : plectrum.circuits.Circuit, optional
        What the piezo feeds in every cell [ND]; default the resistor ``base.rho``. Every
        circuit runs by every method: exact cells of another circuit run its closed form
        per circuit phase (`plectrum.kernels.exact_circuit`), as ``periodic_pluck(...,
        method="exact")`` does.
    dt_sample : float, default 0
        Sample step of x for ``max_displacement`` of taylor cells and of a circuit's exact
        cells [T] (0: NaN there).
    modes : plectrum.modes.Modes, optional
        The beam's higher modes in every cell [ND] (`plectrum.modes`); more than one mode
        runs by taylor (auto picks it; exact refuses, naming ``modes``), and each cell's
        max_clamp_curvature is the event loop's peak of the run.

    Returns
    -------
    dict
        PER_CELL names -> arrays (n_cells,): beam_work and plectrum_work [E],
        harvested_energy [E], max_displacement [W] (the resistor's exact cells: a closed-form
        search; taylor cells and a circuit's exact cells: sampled every dt_sample and
        parabola-refined), max_clamp_curvature [W] (sum c_i q_i's peak with ``modes``, on the
        dense output; else max_displacement), t_end [T], ok [ND] (False:
        the run failed or a pass had too many contacts; its per-pass rows and plectrum_work
        are NaN); ``method`` per cell [ND]; ``passes``: PER_PASS names -> (n_cells,
        revolutions), the per-pass table of `plectrum.kernels.passes` [ND, T, W/T, E]
        (``contact_end`` as its event-kind code).

    Raises
    ------
    ParameterError
        Before any cell runs, naming the field (and the cell's index where one cell is at
        fault): ``cells`` not a mapping of field names to real scalars or 1-D arrays of
        one length; an unknown zone, method or field; a bad value in a cell (each is
        validated as `Parameters`; non-finite ones refused first); revolutions not a whole
        number in 1 … `plectrum.validation.MAX_REVOLUTIONS`, or a cell's span or
        stiffness x time beyond what `plectrum.periodic_pluck` accepts
        (`plectrum.validation.check_cells`); a cell method exact cannot run (gamma != 0, or
        an overlap below the closed form's cancellation limit).
    """
    zone = check_zone(zone)
    if method not in BATCH_METHODS:
        raise ParameterError("method", method, f"must be one of {', '.join(BATCH_METHODS)}")
    base, circuit = circuits.resolve(base, circuit)
    with_circuit = not circuit.is_resistor
    check_circuit(circuit, method, "batch")
    multi = modes is not None and modes.n_modes > 1
    check_modes(modes, "taylor" if multi and method == "auto" else method, circuit)
    circ = circuits.circuit_array(circuit)
    cells, n = cell_arrays(cells)
    values, P = _cell_rows(base, cells, n)
    n_state = N_STATE
    if modes is not None:
        P = np.ascontiguousarray(np.hstack([P, np.tile(modes.kernel_tail(), (n, 1))]))
        n_state = modes.n_state
    # what periodic_pluck refuses (span, stiffness x time, size), for every cell, before any
    # runs: each refusal names the field and the cell
    revolutions = check_cells(values, revolutions, zone)
    w_d = values["w_d"]
    gamma0 = values["gamma"] == 0.0
    # the closed forms' cancellation limit (kernels.closedform.MAX_CANCELLATION): auto runs
    # such cells with taylor, an explicit exact refuses them
    speed = values["R"] * values["omega"]
    closed_ok = np.asarray(closed_form_accurate(speed, values["kappa"], w_d), dtype=bool)
    exact = gamma0 & closed_ok if method == "auto" else np.full(n, method == "exact")
    if multi:  # the closed forms solve one mode
        exact = np.zeros(n, dtype=bool)
    if method == "exact" and not gamma0.all():
        raise ParameterError("gamma", base.gamma, "must be 0 in every cell for method exact")
    if method == "exact" and not closed_ok.all():
        r = _cell(base, values, int(np.flatnonzero(~closed_ok)[0]))
        w_min = min_overlap(r.plucking_speed, r.kappa)
        raise ParameterError("w_d", r.w_d, f"must be >= {w_min:.3g} for method exact at "
                             f"v_p = {r.plucking_speed:.6g} (the closed form's cancellation "
                             "limit); use method auto or taylor")
    per_pass = np.zeros((n, revolutions, len(PER_PASS)))
    per_cell = np.zeros((n, len(PER_CELL)))
    symmetric = zone == "symmetric"
    for use_exact in (True, False):
        sel = np.flatnonzero(exact == use_exact)
        if not sel.size:
            continue
        pp = np.zeros((sel.size, revolutions, len(PER_PASS)))
        pc = np.zeros((sel.size, len(PER_CELL)))
        if use_exact and with_circuit:
            index, stacked = _systems(base, values, sel, circuit)
            over_cells(_exact_circuit_cells, sel.size, P[sel], w_d[sel], index, *stacked,
                       circ, symmetric, revolutions, float(dt_sample), pp, pc)
        elif use_exact:
            index, stacked = _systems(base, values, sel, circuit)
            over_cells(_exact_cells, sel.size, P[sel], w_d[sel], index, *stacked, symmetric,
                       revolutions, pp, pc)
        else:
            opts = engine.Options(float(rtol), float(atol), engine.N_CHECK, engine.MAX_STEPS)
            over_cells(_taylor_cells, sel.size, P[sel], w_d[sel], symmetric, revolutions,
                       opts, circ, float(dt_sample), n_state, pp, pc)
        per_pass[sel], per_cell[sel] = pp, pc
    passes = {name: per_pass[:, :, i] for i, name in enumerate(PER_PASS)}
    passes["plucked"] = passes["plucked"] == 1.0
    out = {name: per_cell[:, i] for i, name in enumerate(PER_CELL)}
    out["passes"] = passes
    out["ok"] = out["ok"] == 1.0
    out["method"] = np.where(exact, "exact", "taylor")
    return out
