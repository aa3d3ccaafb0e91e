"""Drivers: a single pluck from rest, periodic plucking, and sweeps of single plucks.

The rk and taylor methods call the numba event loop of `plectrum.kernels.engine` once with
their stepper; mdtm chains the paper's closed forms (`plectrum.kernels.mdtm`); exact (gamma =
0) runs the closed-form kernel of `plectrum.kernels.exact` (with a circuit other than the
resistor, `plectrum.kernels.exact_circuit`). Every driver checks its input first
(`plectrum.validation`). Results are the small dataclasses of `plectrum.results`.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from . import circuits, validation
from .circuits import Circuit
from .kernels import engine, steppers
from .kernels.circuit import CS_FIELDS, EVENTS_PER_TIME
from .kernels.columns import N_EVENT_COLS, N_SAMPLE_COLS, S_HARVESTED
from .kernels.contact import (
    EVENT_NAMES,
    check_zone,
    geometric_separation_time,
    run_horizon,
    zone_passes,
)
from .kernels.exact import SUMMARY_COLUMNS, exact_run
from .kernels.exact_circuit import exact_circuit_run
from .kernels.mdtm import mdtm_run, mdtm_single_pluck
from .kernels.metrics import rms_from_load_energy, rms_voltage
from .kernels.model import I_LOAD, N_STATE
from .kernels.passes import PASS_COLUMNS, pass_table
from .modes import Modes
from .options import DEFAULT_ATOL, DEFAULT_RTOL, METHODS
from .parameters import ParameterError, Parameters, SimulationError
from .results import EPISODE_COLUMNS, PeriodicPluck, SinglePluck, Trajectory, contact_episodes

__all__ = ["DEFAULT_ATOL", "DEFAULT_RTOL", "METHODS", "STEPPERS", "SWEEP_COLUMNS",
           "SimulationError", "integrate", "pass_frame", "periodic_pluck", "pluck_sweep",
           "single_pluck"]

# One row per single pluck of a sweep, whatever the method (docs/architecture.md, "Vocabulary")
SWEEP_COLUMNS = ("speed", "w_d", *SUMMARY_COLUMNS)

# The event-loop methods and their stepper numbers; mdtm and exact have their own drivers.
STEPPERS = steppers.NAMES


def _check_method(method: str) -> str:
    if method not in METHODS:
        raise ParameterError("method", method, f"must be one of {', '.join(METHODS)}")
    return method


def _check_positive(name, value):
    value = float(value)
    if not (math.isfinite(value) and value > 0):
        raise ParameterError(name, value, "must be finite and > 0")
    return value


def integrate(params: Parameters, entries, exits, t_end: float, t_samples, *, s0=None,
              t0: float = 0.0, method: str = "rk", rtol: float = DEFAULT_RTOL,
              atol: float = DEFAULT_ATOL, max_steps: int = engine.MAX_STEPS,
              circuit: Circuit | None = None, modes: Modes | None = None) -> Trajectory:
    """Integrate through the given zone passes and sample at ``t_samples`` (sorted), the piezo
    loaded by ``circuit`` (default: the resistor ``params.rho``).

    The event loop of `plectrum.kernels.engine` with the rk or taylor stepper; contact is
    possible only inside a pass, from ``entries[i]`` to ``exits[i]``. The drivers
    (`single_pluck`, `periodic_pluck`) compute the passes and call it.

    Parameters
    ----------
    params : Parameters
        The model [ND].
    entries, exits : array_like of float
        Zone entry and exit time of each pass [T], in order.
    t_end : float
        End of the run [T].
    t_samples : array_like of float
        Sample times [T], sorted; those at or before ``t0`` get the start state, those after
        ``t_end`` stay NaN.
    s0 : array_like of float, optional
        The first ``len(s0)`` entries of the start state (x [W], x' [W/T], y [V], then the
        running impulse [W/T], work, dissipated and harvested energy [E]); default rest, all 0.
    t0 : float, default 0
        Start time [T].
    method : {"rk", "taylor"}
        The event-loop stepper [ND]: Dormand-Prince or multistage DTM.
    rtol, atol : float
        Tolerances [ND] (relative) and [W, W/T, V] (absolute), each > 0.
    max_steps : int, default 50 000 000
        Step limit of the run [ND] (``engine.MAX_STEPS``).
    circuit : plectrum.circuits.Circuit, optional
        What the piezo feeds [ND]; default ``Resistor(params.rho)``.
    modes : plectrum.modes.Modes, optional
        The beam's higher modes [ND] (`plectrum.modes`); default none, the paper's model.
        With higher modes ``s0`` may go on with their (q_i, q_i').

    Returns
    -------
    Trajectory
        The kernel's arrays [ND]: samples at ``t_samples`` (``SAMPLE_COLUMNS``, then the
        higher modes' (q_i, q_i')), the event log (``EVENT_COLUMNS``, then the same), the final
        state, step counts, the circuit and its final state.

    Raises
    ------
    ParameterError
        An unknown method or one without an event-loop stepper (mdtm, exact), a tolerance
        that is not > 0.
    SimulationError
        The integration failed (step limit, step underflow); the message names the
        parameter that explains it (`validation.integration_failure`).
    """
    params, circuit = circuits.resolve(params, circuit)
    _check_method(method)
    if method not in STEPPERS:
        raise ParameterError("method", method,
                             "has no event-loop stepper; use plectrum.kernels.mdtm")
    opts = engine.Options(float(rtol), float(atol), engine.N_CHECK, int(max_steps))
    for name, tol in (("rtol", rtol), ("atol", atol)):
        _check_positive(name, tol)
    validation.check_modes(modes, method, circuit)
    p = params.kernel_array()
    n_state, n_extra = N_STATE, 0
    if modes is not None:  # (one mode: a tail of count 0; the loop tracks the curvature)
        p = np.concatenate([p, modes.kernel_tail()])
        n_state, n_extra = modes.n_state, modes.n_state - N_STATE
    c_arr = circuits.circuit_array(circuit)
    state = np.zeros(n_state)
    if s0 is not None:
        state[: len(s0)] = s0
    entries = np.ascontiguousarray(entries, dtype=np.float64)
    exits = np.ascontiguousarray(exits, dtype=np.float64)
    t_samples = np.ascontiguousarray(t_samples, dtype=np.float64)
    samples = np.full((len(t_samples), N_SAMPLE_COLS + n_extra), np.nan)
    capacity = 64 * (len(entries) + 1)
    if not circuit.is_resistor:  # its events: a few per half period pi of the beam
        capacity += int(EVENTS_PER_TIME * max(float(t_end) - float(t0), 0.0))
    while True:
        events = np.zeros((capacity, N_EVENT_COLS + n_extra))
        s_out = np.empty(n_state + (modes is not None))  # then the peak clamp curvature
        c_out = np.zeros(len(CS_FIELDS))
        status, n_events, n_steps, n_rej = engine.run(
            STEPPERS[method], opts, p, c_arr, state, float(t0), float(t_end), entries, exits,
            t_samples, samples, events, s_out, c_out)
        if status != engine.STATUS_EVENT_CAPACITY:
            break
        capacity *= 4
    if status != engine.STATUS_OK:
        raise SimulationError(validation.integration_failure(
            params, engine.STATUS_MESSAGES[status], t_end, rtol, max_steps))

    peak = None if modes is None else float(s_out[-1])
    return Trajectory(params, method, t_samples, samples, events[:n_events], s_out[:n_state],
                      float(t_end), n_steps, n_rej, circuit=circuit,
                      circuit_state=dict(zip(CS_FIELDS, c_out.tolist(), strict=True)),
                      modes=modes, max_clamp_curvature=peak)


def single_pluck(params: Parameters, speed: float | None = None, *, t_end: float = 500.0,
                 n_samples: int = 5001, method: str = "rk", vary: str = "omega",
                 rms_window=None, rtol: float = DEFAULT_RTOL, atol: float = DEFAULT_ATOL,
                 circuit: Circuit | None = None, modes: Modes | None = None,
                 **method_options) -> SinglePluck:
    """Pluck the beam at rest once; time tau = 0 at first contact (u = x = 0, rising).

    Units in brackets are the model's scales: W length, T = 1/omega_n time, V voltage, E
    energy, ND a ratio, count, flag, name or object (docs/architecture.md, "Docstrings").

    Parameters
    ----------
    params : Parameters
        The model [ND]; its phi0 is set to 0 (first contact at tau = 0).
    speed : float, optional
        Plucking speed v_p = R omega [W/T]; default the params' own.
    t_end : float, default 500
        End of the run [T]; must exceed the zone exit.
    n_samples : int, default 5001
        Samples of the series, evenly spaced over 0 <= tau <= t_end [ND], at least 2.
    method : {"rk", "taylor", "exact", "mdtm"}
        The solver [ND]: Dormand-Prince, multistage DTM, the closed form (gamma = 0) or the
        paper's Laplace-Pade closed form.
    vary : {"omega", "radius"}
        Which of omega and R changes to reach ``speed`` [ND].
    rms_window : tuple of float, optional
        (a, b) of the RMS voltage [T]; default (0, t_end).
    rtol, atol : float
        Tolerances of rk and taylor [ND] (relative) and [W, W/T, V] (absolute: one value for
        x, v and y).
    circuit : plectrum.circuits.Circuit, optional
        What the piezo feeds [ND]; default ``Resistor(params.rho)`` (eq. 7). rk, taylor and
        exact (gamma = 0) run every circuit, mdtm the resistor only.
    modes : plectrum.modes.Modes, optional
        The beam's higher modes [ND]; default none (the paper's model). rk and taylor run
        them (with the resistor); the summary then has the clamp curvature and each mode's
        energy at release.
    **method_options
        Options of the mdtm chain [ND]: ``M``, the Pade order (default 5), and ``order``, the
        terms of the DTM series (default 2 M + 4); the other methods ignore them.

    Returns
    -------
    SinglePluck
        The pluck [ND]: separation time [T], impulse [W/T], harvested energy [E], the
        series (``.series``), events and episodes, and the circuit's state (the properties
        of ``CircuitResult``).

    Raises
    ------
    ParameterError
        A bad value, naming its field, before any compute.
    SimulationError
        The integration failed, or an mdtm result outside its verified box at gamma = 0
        differs from its taylor check by more than ``validation.MDTM_WARN_THRESHOLD``.
    """
    _check_method(method)
    params, circuit = circuits.resolve(params, circuit)
    validation.check_circuit(circuit, method)
    validation.check_modes(modes, method, circuit)
    p = params.with_speed(speed, vary) if speed is not None else params
    if p.phi0 != 0.0:
        p = p.replace(phi0=0.0)  # u(0) = 0 rising: first contact at tau = 0
    validation.check_single(p, method, t_end, n_samples, rtol, atol)
    t_end = _check_positive("t_end", t_end)
    validation.check_modes(modes, method, circuit, span=t_end)  # the fastest mode x time
    t_geo = geometric_separation_time(p)
    if t_end <= t_geo:
        raise ParameterError("t_end", t_end, f"must exceed the contact zone exit {t_geo:.6g}")
    if int(n_samples) < 2:
        raise ParameterError("n_samples", n_samples, "must be >= 2")
    t_samples = np.linspace(0.0, t_end, int(n_samples))
    if method == "mdtm":
        traj = mdtm_single_pluck(p, t_end, t_samples, **method_options)
    elif method == "exact":
        traj = _exact(p, [0.0], [t_geo], t_end, t_samples, circuit)
    else:
        traj = integrate(p, [0.0], [t_geo], t_end, t_samples, method=method, rtol=rtol,
                         atol=atol, circuit=circuit, modes=modes)
    eps = contact_episodes(traj.events, p)
    if len(eps["separation_time"]) == 0:  # cannot happen from rest (delta rises from 0)
        raise SimulationError("no contact in a single pluck")
    window = (0.0, t_end) if rms_window is None else tuple(float(w) for w in rms_window)
    return _finish(SinglePluck(
        params=p,
        speed=p.plucking_speed,
        method=method,
        trajectory=traj,
        episode_columns=eps,
        separation_time=float(eps["separation_time"][-1]),
        contact_end=str(eps["contact_end"][-1]),
        impulse=float(eps["impulse"].sum()),
        release_state=(float(eps["release_x"][-1]), float(eps["release_v"][-1]),
                       float(eps["release_y"][-1])),
        max_contact_force=float(eps["max_contact_force"].max()),
        rms_voltage=(rms_voltage(traj.t, traj.samples[:, S_HARVESTED], p, window)
                     if circuit.is_resistor else math.nan),
        rms_window=window,
        harvested_energy=float(traj.final_state[I_LOAD]),
        stats={"n_steps": traj.n_steps, "n_rejected": traj.n_rejected},
    ))


def periodic_pluck(params: Parameters, omega: float | None = None, revolutions: int = 5, *,
                   zone: str = "rising", t_end: float | None = None, dt_sample: float = 0.1,
                   method: str = "rk", rtol: float = DEFAULT_RTOL,
                   atol: float = DEFAULT_ATOL, circuit: Circuit | None = None,
                   modes: Modes | None = None) -> PeriodicPluck:
    """Periodic plucking from rest: the plectrum at phase phi0 at t = 0, ``revolutions``
    zone passes.

    Passes are numbered 1, 2, ... as the plectrum goes through the zone (one under way at
    t = 0 counts, from t = 0). The run ends half a period after the last pass's exit unless
    ``t_end`` is given.

    Parameters
    ----------
    params : Parameters
        The model [ND].
    omega : float, optional
        Rotation rate [1/T]; default the params' own.
    revolutions : int, default 5
        Zone passes to simulate [ND].
    zone : {"rising", "symmetric"}
        The contact zone [ND]: 0 <= u <= w_d (eq. 24) or |u| <= w_d (eq. 25).
    t_end : float, optional
        End of the run [T]; default half a period after the last pass.
    dt_sample : float, default 0.1
        Sample step of the series [T].
    method : {"rk", "taylor", "exact", "mdtm"}
        The solver [ND], as for `single_pluck`.
    rtol, atol : float
        Tolerances of rk and taylor [ND] (relative) and [W, W/T, V] (absolute).
    circuit : plectrum.circuits.Circuit, optional
        What the piezo feeds [ND], as for `single_pluck`.
    modes : plectrum.modes.Modes, optional
        The beam's higher modes [ND], as for `single_pluck`.

    Returns
    -------
    PeriodicPluck
        The run [ND]: one row per pass (``.passes``: plucked, impulse [W/T], harvested
        energy [E]), the series, events and episodes, the RMS voltage [V] (from the load
        energy over the run; NaN with a circuit other than the resistor).

    Raises
    ------
    ParameterError
        A bad value, naming its field, before any compute.
    SimulationError
        As for `single_pluck`.
    """
    _check_method(method)
    params, circuit = circuits.resolve(params, circuit)
    validation.check_circuit(circuit, method, "periodic")
    validation.check_modes(modes, method, circuit)
    zone = check_zone(zone)
    p = params.replace(omega=omega) if omega is not None else params
    validation.check_periodic(p, method, revolutions, zone, t_end, dt_sample, rtol, atol)
    if int(revolutions) != revolutions or revolutions < 1:
        raise ParameterError("revolutions", revolutions, "must be a whole number >= 1")
    revolutions = int(revolutions)
    entries, exits = zone_passes(p, zone, 0.0, revolutions)
    if t_end is None:
        t_end = run_horizon(exits[-1], p.omega, p.n_plectra)
    t_end = _check_positive("t_end", t_end)
    validation.check_modes(modes, method, circuit, span=t_end)  # the fastest mode x time
    dt_sample = _check_positive("dt_sample", dt_sample)
    n = int(math.floor(t_end / dt_sample + 1e-9)) + 1
    t_samples = np.linspace(0.0, dt_sample * (n - 1), n)
    if t_samples[-1] < t_end:
        t_samples = np.append(t_samples, t_end)
    if method == "mdtm":
        traj = mdtm_run(p, entries, exits, t_end, t_samples)
    elif method == "exact":
        traj = _exact(p, entries, exits, t_end, t_samples, circuit)
    else:
        traj = integrate(p, entries, exits, t_end, t_samples, method=method, rtol=rtol,
                         atol=atol, circuit=circuit, modes=modes)
    eps = contact_episodes(traj.events, p)
    episodes = pd.DataFrame(eps, columns=list(EPISODE_COLUMNS))
    n_rows = int(np.count_nonzero(entries < t_end))  # passes that start inside the run
    per_pass = np.zeros((revolutions, len(PASS_COLUMNS)))
    pass_table(traj.events, len(traj.events), traj.final_state, p.kernel_array(), per_pass)
    table = pass_frame(per_pass[:n_rows], entries[:n_rows], exits[:n_rows])
    harvested = float(traj.final_state[I_LOAD])
    rms = (rms_from_load_energy(harvested, p.rho, p.theta_e, t_end)
           if circuit.is_resistor else math.nan)
    return _finish(PeriodicPluck(p, zone, method, traj, table, episodes, rms,
                                           harvested, {"n_steps": traj.n_steps,
                                                       "n_rejected": traj.n_rejected,
                                                       "t_end": t_end}))


def _exact(p, entries, exits, t_end, t_samples, circuit):
    """The exact kernel: the resistor's (`plectrum.kernels.exact`) or, for any other
    circuit, the closed form per circuit phase (`plectrum.kernels.exact_circuit`)."""
    if circuit.is_resistor:
        return exact_run(p, entries, exits, t_end, t_samples)
    return exact_circuit_run(p, circuit, entries, exits, t_end, t_samples)


def _finish(result):
    """After a driver's run: an mdtm result outside the box where it is exact gets its error
    estimate against a taylor run of the same case (`validation.judge_mdtm`)."""
    zone = getattr(result, "zone", "rising")
    if result.method != "mdtm" or not validation.mdtm_needs_reference(result.params, zone):
        if result.method == "mdtm":
            validation.judge_mdtm(result, None, None)
        return result
    tol = {"rtol": validation.MDTM_CHECK_RTOL, "atol": validation.MDTM_CHECK_RTOL * 1e-2}
    if isinstance(result, PeriodicPluck):
        ref = periodic_pluck(result.params, revolutions=len(result.passes),
                             zone=result.zone, t_end=result.stats["t_end"],
                             dt_sample=result.stats["t_end"], method="taylor", **tol)
        impulse = float(ref.passes["impulse"].sum())
    else:
        ref = single_pluck(result.params, t_end=result.trajectory.t_end, n_samples=2,
                           method="taylor", **tol)
        impulse = ref.impulse
    validation.judge_mdtm(result, impulse, ref.harvested_energy)
    return result


def pluck_sweep(params: Parameters, *, speeds=None, overlaps=None, t_end: float = 500.0,
                vary: str = "omega", method: str = "rk",
                rtol: float = DEFAULT_RTOL, atol: float = DEFAULT_ATOL,
                progress: bool = False, circuit: Circuit | None = None,
                modes: Modes | None = None) -> pd.DataFrame:
    """Single plucks over plucking speeds (at the params' overlap) or overlaps (at its
    speed): `single_pluck` per point, summaries only.

    Parameters
    ----------
    params : Parameters
        The model [ND].
    speeds : array_like, optional
        Plucking speeds v_p [W/T]; give exactly one of ``speeds`` and ``overlaps``.
    overlaps : array_like, optional
        Overlaps w_d [W].
    t_end : float, default 500
        End of each pluck [T].
    vary : {"omega", "radius"}
        Which of omega and R changes to reach a speed [ND].
    method : {"rk", "taylor", "exact", "mdtm"}
        The solver [ND].
    rtol, atol : float
        Tolerances of rk and taylor [ND] (relative) and [W, W/T, V] (absolute).
    progress : bool, default False
        A progress bar on stderr [ND].
    circuit : plectrum.circuits.Circuit, optional
        What the piezo feeds [ND].
    modes : plectrum.modes.Modes, optional
        The beam's higher modes [ND], as for `single_pluck`; the table then adds
        ``max_clamp_curvature`` [W] (the pluck's peak of sum c_i q_i).

    Returns
    -------
    pandas.DataFrame
        One row per pluck [ND], the columns of `SWEEP_COLUMNS` (the same for every
        method and for `plectrum.kernels.exact.sweep`): speed [W/T], w_d [W],
        separation_time [T], contact_end (name), impulse [W/T], max_contact_force [W],
        release_x [W], release_v [W/T], release_y [V], rms_voltage [V] (from the load-energy
        quadrature over (0, t_end); NaN with a circuit other than the resistor),
        harvested_energy [E].

    Raises
    ------
    ParameterError
        Neither or both of ``speeds`` and ``overlaps``, more than
        ``validation.MAX_SWEEP_POINTS`` points, or a bad value of a pluck.
    """
    if (speeds is None) == (overlaps is None):
        raise ParameterError("sweep", (speeds, overlaps), "give exactly one of speeds, overlaps")
    validation.check_sweep(len(speeds if speeds is not None else overlaps))
    validation.check_modes(modes, method, circuit)
    cases = ([(float(s), params.w_d) for s in speeds] if speeds is not None
             else [(params.plucking_speed, float(w)) for w in overlaps])
    if progress:
        from tqdm import tqdm

        cases = tqdm(cases, desc="plucks", unit="pluck")
    rows = []
    for speed, w_d in cases:
        res = single_pluck(params.replace(w_d=w_d), speed, t_end=t_end, n_samples=2,
                           vary=vary, method=method, rtol=rtol, atol=atol, circuit=circuit,
                           modes=modes)
        rows.append({"speed": speed, "w_d": w_d, "separation_time": res.separation_time,
                     "contact_end": res.contact_end, "impulse": res.impulse,
                     "max_contact_force": res.max_contact_force,
                     "release_x": res.release_state[0], "release_v": res.release_state[1],
                     "release_y": res.release_state[2],
                     "rms_voltage": res.rms_voltage, "harvested_energy": res.harvested_energy,
                     "max_clamp_curvature": res.trajectory.max_clamp_curvature})
    columns = list(SWEEP_COLUMNS) + (["max_clamp_curvature"] if modes is not None else [])
    return pd.DataFrame(rows, columns=columns)


def pass_frame(per_pass, entries, exits) -> pd.DataFrame:
    """The per-pass table of a periodic run: pass (from 1), zone_entry, zone_exit and the
    PASS_COLUMNS of `plectrum.kernels.passes.pass_table` (contact_end as its name, "" where
    the pass did not pluck).

    Parameters
    ----------
    per_pass : numpy.ndarray
        float, (n_passes, len(PASS_COLUMNS)), as `plectrum.kernels.passes.pass_table` fills
        it [ND, T, W/T, W, E] (each column in its own unit).
    entries, exits : array_like of float
        Zone entry and exit time of each pass [T], one per row.

    Returns
    -------
    pandas.DataFrame
        One row per pass [ND]: pass, zone_entry and zone_exit [T], plucked (bool),
        n_contacts (int), contact_start and separation_time [T] (NaN if not plucked),
        contact_end (name), impulse [W/T], max_contact_force [W], pass_harvested_energy,
        beam_work and plectrum_work [E], entry_delta [W].
    """
    df = pd.DataFrame(per_pass, columns=list(PASS_COLUMNS))
    df.insert(0, "zone_exit", np.asarray(exits, dtype=float))
    df.insert(0, "zone_entry", np.asarray(entries, dtype=float))
    df.insert(0, "pass", np.arange(1, len(df) + 1))
    df["plucked"] = df["plucked"] == 1.0
    df["n_contacts"] = df["n_contacts"].astype(int)
    df["contact_end"] = ["" if np.isnan(k) else EVENT_NAMES[int(k)] for k in df["contact_end"]]
    return df
