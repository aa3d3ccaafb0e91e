"""Beyond the paper: design maps, load and coupling, nonlinearity (the sensitivity study is
`plectrum.design.sensitivity`, the best design `plectrum.design.optimum`).

Every study here is a batch of independent periodic-plucking runs ("cells"), and every cell goes
through ONE function, `simulate_cells`: gamma = 0 cells run in the exact batch kernel
(`plectrum.batch.periodic_cells`, cells on numba's threads), the others through
`plectrum.periodic_pluck` (or the batch kernel's taylor cells: see its docstring), under the
contract stated in its docstring.

Definitions used throughout (docs/architecture.md, "Power and energy"): the load power is
P = (rho/theta_e) y^2 and the harvested energy is its time integral. A cell starts with the beam
at rest at t = 0 and the plectrum at phase phi0; passes are numbered 1, 2, ... as for
`plectrum.periodic_pluck`, whose default end time (half a period after the last pass's
zone exit) is the cell's elapsed time.

* ``mean_power``     harvested energy / elapsed time t_end,
* ``energy_per_pass`` harvested energy / number of passes,
* ``energy_per_pluck`` harvested energy / number of plucked passes,
* ``efficiency``     harvested energy / work done by the plectrum drive, ``plectrum_work`` (the
  integral of f u'; ``beam_work``, the integral of f x', is the part that reached the beam:
  they differ by the contact spring's energy kappa delta^2/2 at each geometric release,
  `plectrum.kernels.passes`),
* ``pattern``        the plucking pattern after the transient (the first 10 passes): ``every``,
  ``every 2nd``, ``every 3rd``, ... (one pluck per period), ``2 in 5`` (two plucks per period
  of five passes), ``irregular`` (no period that repeats at least twice), ``none``.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Mapping

import numpy as np
import pandas as pd

from ..batch import cell_arrays, check_batch, periodic_cells
from ..kernels.closedform import closed_form_accurate
from ..kernels.columns import EV_X, S_X
from ..kernels.metrics import max_abs_sampled
from ..kernels.model import I_WORK
from ..options import DEFAULT_ATOL, DEFAULT_RTOL, FRAGILE_MARGIN
from ..parameters import ParameterError, Parameters
from ..simulate import periodic_pluck, single_pluck
from ..validation import check_circuit, check_modes

__all__ = ["BAND_COLUMNS", "CELL_KEYS", "CONVERGED_RTOL", "DEFAULT_BAND_POINTS",
           "DEFAULT_DT_SAMPLE", "DEFAULT_METHOD", "FIELDS", "FRAGILE_MARGIN", "MAP_COLUMNS",
           "PASS_KEYS", "PROGRESS_CHUNK", "TRANSIENT", "axis_values", "band_offsets",
           "band_summary", "cells_table", "check_convergence", "chunk_slice", "classify_pattern",
           "classify_patterns", "entry_margin", "evaluate_cells", "gamma_map", "gamma_single",
           "gather", "grid_cells", "grid_map", "load_coupling_map", "max_abs_displacement",
           "optimal_rho", "optimum_per_overlap", "ordinal", "pattern_name", "pattern_period",
           "pluck_map", "plucked_pass_strings", "point_table", "refine_intervals", "refine_map",
           "si_load_speed_map", "simulate_cells", "single_energy", "write_gathered"]

PASS_KEYS = ("plucked", "impulse", "pass_harvested_energy", "max_contact_force", "entry_delta")
CELL_KEYS = ("beam_work", "plectrum_work", "harvested_energy", "max_displacement", "t_end")
MAP_COLUMNS = ("omega", "w_d", "zone", "revolutions", "plucked_passes", "n_plucked",
               "pluck_fraction", "pattern", "pattern_period", "energy_per_pass",
               "energy_per_pluck", "mean_power", "max_contact_force", "max_displacement",
               "efficiency", "harvested_energy", "plectrum_work", "beam_work", "t_end",
               "entry_margin", "fragile")
BAND_COLUMNS = ("band_mean_power", "band_min_power", "band_max_contact_force",
                "band_max_displacement", "band_min_pluck_fraction")
TRANSIENT = 10
CONVERGED_RTOL = 1e-6  # converged: mean_power of the recomputation within this, relative
DEFAULT_BAND_POINTS = 9
PROGRESS_CHUNK = 4096  # cells per batch call when a progress bar is shown
DEFAULT_METHOD = "auto"  # exact where gamma = 0 (plectrum.batch), taylor elsewhere
DEFAULT_DT_SAMPLE = 0.1
FIELDS = ("eta", "gamma", "kappa", "R", "omega", "phi0", "w_d", "rho", "theta_e", "n_plectra")


# --- the one per-cell entry point -------------------------------------------------------------


def _progress(iterable, progress, total, desc):
    if not progress:
        return iterable
    from tqdm import tqdm

    file = progress if hasattr(progress, "write") else sys.stderr
    return tqdm(iterable, total=total, desc=desc, unit="cell", file=file, mininterval=2.0)


def max_abs_displacement(t, x, event_x=()) -> float:
    """max |x| from uniformly spaced samples, every local maximum of |x| refined by the
    parabola through it and its two neighbours (the global maximum may sit between the
    samples of a peak whose top sample is not the largest), and the exact event states
    (contact starts/ends): `plectrum.kernels.metrics.max_abs_sampled`, which the batch
    kernel's sampled cells call too.

    Parameters
    ----------
    t : array_like of float
        Uniformly spaced sample times [T].
    x : array_like of float
        The tip displacement at ``t`` [W].
    event_x : array_like of float, default ()
        x at the events [W].

    Returns
    -------
    float
        max |x| [W].
    """
    return float(max_abs_sampled(np.ascontiguousarray(t, dtype=np.float64),
                                 np.ascontiguousarray(x, dtype=np.float64),
                                 np.ascontiguousarray(event_x, dtype=np.float64)))


def _closed_form_accurate(base: Parameters, arrays: Mapping, n: int) -> np.ndarray:
    """Per cell: inside the closed forms' cancellation limit (closedform.MAX_CANCELLATION)."""
    def field(name):
        return arrays.get(name, np.full(n, getattr(base, name)))

    return closed_form_accurate(field("R") * field("omega"), field("kappa"), field("w_d"))


def _in_chunks(base, arrays, n, progress, *args, **kw) -> dict:
    """`simulate_cells` over chunks of PROGRESS_CHUNK cells with one progress bar."""
    from tqdm import tqdm

    parts = []
    file = progress if hasattr(progress, "write") else sys.stderr
    with tqdm(total=n, desc="cells", unit="cell", file=file, mininterval=2.0) as bar:
        for lo in range(0, n, PROGRESS_CHUNK):
            part = {k: a[lo:lo + PROGRESS_CHUNK] for k, a in arrays.items()}
            parts.append(simulate_cells(base, part, *args, **kw))
            bar.update(min(PROGRESS_CHUNK, n - lo))
    return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}


def simulate_cells(base: Parameters, cells: Mapping, revolutions: int = 30,
                   zone: str = "rising", *, method: str = DEFAULT_METHOD,
                   dt_sample: float = DEFAULT_DT_SAMPLE, rtol: float = 1e-10,
                   atol: float = 1e-12, progress=False, displacement: bool = True,
                   circuit=None, modes=None) -> dict:
    """Periodic plucking from rest for a batch of independent cells.

    Contract (what a batch kernel must reproduce):

    * ``cells`` maps Parameters field names (any of `FIELDS`: eta, gamma, kappa, R, omega,
      phi0, w_d, rho, theta_e, n_plectra) to 1-D arrays of one common length n (length-1
      arrays and scalars are broadcast). Cell i is ``base.replace(**{k: cells[k][i]})``;
      fields not given are base's.
    * Each cell is ``periodic_pluck(cell, revolutions=revolutions, zone=zone, method=m)`` with
      m = ``method``, or for "auto" the exact method where gamma = 0 and the closed form is
      accurate (``kernels.closedform.MAX_CANCELLATION``), taylor elsewhere;
      exact cells run in one parallel numba call (`plectrum.batch.periodic_cells`):
      beam at rest at t = 0, plectrum at phase phi0, ``revolutions`` zone passes, end time
      t_end = last zone exit + half a period.

    Parameters
    ----------
    base : Parameters
        The model [ND]; the cells change some of its fields.
    cells : mapping
        Field name -> values, one per cell, in the fields' units [W, 1/T, rad, ND].
    revolutions : int, default 30
        Zone passes per cell [ND].
    zone : {"rising", "symmetric"}
        The contact zone [ND].
    method : {"auto", "exact", "taylor", "rk", "mdtm"}
        The solver [ND]; ``auto`` as above. rk and mdtm cells run one ``periodic_pluck``
        each; so do taylor cells (auto's too), unless ``displacement`` is False or a circuit
        other than the resistor puts them in the batch kernel.
    dt_sample : float, default 0.1
        Sample step of x for ``max_displacement`` of taylor and rk cells [T].
    rtol, atol : float, default 1e-10, 1e-12
        Tolerances of taylor and rk cells [ND] (relative) and [W, W/T, V] (absolute).
    progress : bool or file, default False
        True or a file: a tqdm bar [ND] (over chunks of PROGRESS_CHUNK cells; each cell is
        computed alone, so chunking does not change a bit).
    displacement : bool, default True
        False (a study that does not read ``max_displacement``, e.g. the Sobol model) runs
        the taylor cells in the batch kernel too, with ``max_displacement`` NaN there [ND].
    circuit : plectrum.circuits.Circuit, optional
        What the piezo feeds in every cell [ND]; default the resistor ``base.rho``. A circuit
        other than the resistor runs every cell in the batch kernel (``auto``: its closed form
        where gamma = 0 and the closed form is accurate, taylor elsewhere), which samples x
        every ``dt_sample`` for ``max_displacement`` as periodic_pluck does (rk: one
        ``periodic_pluck`` per cell).
    modes : plectrum.modes.Modes, optional
        The beam's higher modes in every cell [ND] (`plectrum.modes`): more than one runs by
        taylor in the batch kernel (auto, taylor) or one rk ``periodic_pluck`` per cell;
        the result then has ``max_clamp_curvature`` [W] per cell (the event loop's peak of
        sum c_i q_i; with one mode, max |x|).

    Returns
    -------
    dict
        float64 numpy arrays (``plucked`` and ``exact`` are bool) [ND]. Per pass, shape (n,
        revolutions), the pass table's columns (`plectrum.kernels.passes`): ``plucked`` (the
        pass had a contact), ``impulse`` [W/T] (integral of f over the pass's contacts),
        ``pass_harvested_energy`` [E] (load energy from this pass's zone entry to the next
        one's, the last pass to t_end), ``max_contact_force`` [W] (0 if no contact),
        ``entry_delta`` [W] (delta = u - x at the zone entry). Per cell, shape (n,):
        ``beam_work`` [E] (the integral of f x'), ``plectrum_work`` [E] (the integral of f
        u', the drive's work), ``harvested_energy`` [E] (the sum of
        ``pass_harvested_energy``; with a pre-charged storage capacitor and a load, plus its
        drain before pass 1), ``max_displacement`` [W] (max |x| over the run), ``t_end``
        [T], ``w_d`` [W] (the cell's overlap), ``exact`` (the exact method computed it).

    Raises
    ------
    ParameterError
        An unknown field, per-cell arrays of different lengths, a circuit other than the
        resistor with method mdtm, or a bad cell (as for `plectrum.periodic_pluck` and
        `plectrum.batch.periodic_cells`).

    Notes
    -----
    Accuracy: the integrator's (rtol/atol; exact cells: round-off), except
    ``max_displacement`` of taylor/rk cells: the largest of the exact event states and the
    samples every ``dt_sample``, each peak parabola-refined (`max_abs_displacement`):
    within 3e-4 relative of the true max |x| at dt_sample = 0.1 (1.6e-4 measured over gamma
    0.01-0.1, omega 0.05-0.3, w_d 0.75-7.5; the stiff contact spring, frequency
    sqrt(1 + kappa) ~ 18, bends x faster than a parabola through samples 0.1 apart), within
    1e-5 at 0.02; tests/test_robust_design.py checks both at gamma > 0. Sampling costs
    ~10 % of a cell's time at dt_sample = 0.1.
    """
    # every cell checked as periodic_pluck would check it, before the first one runs
    arrays, n, revolutions = check_batch(base, cells, revolutions, zone)
    if progress and n > PROGRESS_CHUNK:  # the batch in chunks, so a bar can move
        return _in_chunks(base, arrays, n, progress, revolutions, zone, method=method,
                          dt_sample=dt_sample, rtol=rtol, atol=atol, displacement=displacement,
                          circuit=circuit, modes=modes)
    out = {k: np.zeros((n, revolutions)) for k in PASS_KEYS}
    out["plucked"] = np.zeros((n, revolutions), dtype=bool)
    keys = CELL_KEYS + (("max_clamp_curvature",) if modes is not None else ())
    out.update({k: np.zeros(n) for k in keys})
    out["w_d"] = np.array(arrays.get("w_d", np.full(n, base.w_d)), dtype=np.float64)
    out["exact"] = np.zeros(n, dtype=bool)
    fast, batch_method, batch_dt = _batch_cells(base, arrays, n, method, displacement, circuit,
                                                dt_sample, modes)
    if fast.size:
        batch = periodic_cells(base, {k: a[fast] for k, a in arrays.items()}, revolutions,
                               zone, method=batch_method, rtol=rtol, atol=atol, circuit=circuit,
                               dt_sample=batch_dt, modes=modes)
        for key in PASS_KEYS:
            out[key][fast] = batch["passes"][key]
        for key in keys:
            out[key][fast] = batch[key]
        # a cell with more contacts per pass than the kernel's event log holds (a wildly
        # chattering pluck) is not lost: it runs again below through periodic_pluck
        out["exact"][fast] = np.asarray(batch["method"]) == "exact"
        fast = fast[batch["ok"]]
    slow = np.setdiff1d(np.arange(n), fast)
    loop_method = "taylor" if method == "auto" else method
    out["exact"][slow] = loop_method == "exact"
    for i in _progress(slow, progress, slow.size, "cells"):
        _one_cell(base.replace(**{k: float(a[i]) for k, a in arrays.items()}), i, out,
                  revolutions, zone, loop_method, dt_sample, rtol, atol, circuit, modes)
    return out


def _batch_cells(base, arrays, n, method, displacement, circuit, dt_sample, modes=None):
    """The cells `simulate_cells` runs in the batch kernel, its method there and its
    sampling of x (0: none)."""
    with_circuit = circuit is not None and not circuit.is_resistor
    check_circuit(circuit, method, "map")
    if modes is not None and modes.n_modes > 1:  # the event loop's cells (closed forms: N = 1)
        check_modes(modes, "taylor" if method == "auto" else method, circuit)
        if method in ("auto", "taylor"):
            return np.arange(n), "taylor", dt_sample if displacement else 0.0
        return np.zeros(0, int), method, 0.0
    if not displacement and method in ("auto", "taylor"):
        return np.arange(n), method, 0.0
    if with_circuit and method in ("auto", "exact", "taylor"):  # sampled cells in the batch
        return np.arange(n), method, dt_sample
    if with_circuit:  # rk: one run per cell
        return np.zeros(0, int), "rk", 0.0
    linear = arrays.get("gamma", np.full(n, base.gamma)) == 0.0
    if method == "auto":  # the closed form where it is accurate (an explicit exact refuses)
        linear &= _closed_form_accurate(base, arrays, n)
    fast = np.flatnonzero(linear) if method in ("auto", "exact") else np.zeros(0, int)
    return fast, "exact", 0.0


def _one_cell(p, i, out, revolutions, zone, method, dt_sample, rtol, atol, circuit=None,
              modes=None):
    """Cell i of `simulate_cells` through periodic_pluck, into ``out``."""
    res = periodic_pluck(p, revolutions=revolutions, zone=zone, method=method,
                         dt_sample=dt_sample, rtol=rtol, atol=atol, circuit=circuit,
                         modes=modes)
    rev = res.passes
    m = len(rev)
    for key in PASS_KEYS:
        out[key][i, :m] = rev[key].to_numpy()
    traj = res.trajectory
    out["beam_work"][i] = traj.final_state[I_WORK]
    out["plectrum_work"][i] = traj.final_state[I_WORK] + float(
        (rev["plectrum_work"] - rev["beam_work"]).sum())
    out["harvested_energy"][i] = res.harvested_energy
    out["max_displacement"][i] = max_abs_displacement(traj.t, traj.samples[:, S_X],
                                                      traj.events[:, EV_X])
    if modes is not None:
        out["max_clamp_curvature"][i] = traj.max_clamp_curvature
    out["t_end"][i] = res.stats["t_end"]


# --- patterns ------------------------------------------------------------------------------------


def ordinal(k: int) -> str:
    """The English ordinal of a count: 1st, 2nd, 3rd, 4th, ..., 11th ... 20th, 21st.

    Parameters
    ----------
    k : int
        The count [ND].

    Returns
    -------
    str
        ``k`` with its suffix [ND].
    """
    if 10 <= k % 100 <= 20:
        suffix = "th"
    else:
        suffix = {1: "st", 2: "nd", 3: "rd"}.get(k % 10, "th")
    return f"{k}{suffix}"


def pattern_period(plucked) -> int:
    """Smallest period k of the boolean sequence that repeats at least twice; 0 if nothing
    plucks, -1 if no period fits (irregular).

    Parameters
    ----------
    plucked : array_like of bool
        Whether each pass plucked, in pass order [ND].

    Returns
    -------
    int
        The period in passes [ND] (k <= len / 2), 0 or -1.
    """
    seq = np.asarray(plucked, dtype=bool)
    if not seq.any():
        return 0
    for k in range(1, seq.size // 2 + 1):
        if np.array_equal(seq[k:], seq[:-k]):
            return k
    return -1


def classify_pattern(plucked, transient: int = TRANSIENT) -> str:
    """The pattern of the passes after ``transient`` (at most a third of the passes are
    skipped, so short runs still get a pattern): every, every 2nd, ..., 'm in k', irregular,
    none.

    Parameters
    ----------
    plucked : array_like of bool
        Whether each pass plucked, in pass order [ND].
    transient : int, default 10
        Passes to skip first [ND] (at most a third of them).

    Returns
    -------
    str
        The pattern's name [ND] (`pattern_name`).
    """
    seq = np.asarray(plucked, dtype=bool)
    seq = seq[transient_passes(seq.size, transient):]
    k = pattern_period(seq)
    return pattern_name(k, int(seq[:k].sum()) if k > 0 else 0)


def pattern_name(period: int, plucks: int) -> str:
    """The pattern's name from its period (0: nothing plucks, -1: irregular) and the plucks in
    one period: every, every 2nd, ..., 'm in k', irregular, none.

    Parameters
    ----------
    period : int
        The period in passes [ND] (`pattern_period`).
    plucks : int
        Plucked passes in one period [ND].

    Returns
    -------
    str
        "none" (period 0), "irregular" (period < 0), "every" (every pass of the period
        plucks), "every k-th" (one pluck per period k) or "m in k" [ND].
    """
    if period == 0:
        return "none"
    if period < 0:
        return "irregular"
    if plucks == period:
        return "every"
    return f"every {ordinal(period)}" if plucks == 1 else f"{plucks} in {period}"


def classify_patterns(plucked, transient: int = TRANSIENT) -> tuple[list[str], np.ndarray]:
    """`classify_pattern` and the tail's `pattern_period` of every row of a boolean
    (cells x passes) array at once, vectorised over the rows (the same strings and periods).

    Parameters
    ----------
    plucked : array_like of bool
        (n_cells, n_passes): whether each pass of each cell plucked [ND].
    transient : int, default 10
        Passes to skip first [ND] (at most a third of them).

    Returns
    -------
    names : list of str
        The pattern of each row [ND].
    periods : numpy.ndarray
        int, (n_cells,): the period of each row's tail in passes [ND] (0: nothing plucks,
        -1: irregular).
    """
    P = np.asarray(plucked, dtype=bool)
    n, m = P.shape
    T = P[:, transient_passes(m, transient):]
    period = np.where(T.any(axis=1), -1, 0)
    open_ = period < 0
    for k in range(1, T.shape[1] // 2 + 1):
        if not open_.any():
            break
        ok = open_ & (T[:, k:] == T[:, :-k]).all(axis=1)
        period[ok] = k
        open_ &= ~ok
    # plucks in one period: the running count at column k (k <= 0: not needed, 0)
    counts = np.concatenate([np.zeros((n, 1), int), np.cumsum(T, axis=1)], axis=1)
    ones = np.take_along_axis(counts, np.maximum(period, 0)[:, None], axis=1)[:, 0]
    names: dict[tuple[int, int], str] = {}
    for key in set(zip(period.tolist(), ones.tolist(), strict=True)):
        names[key] = pattern_name(*key)
    return [names[key] for key in zip(period.tolist(), ones.tolist(), strict=True)], period


def plucked_pass_strings(plucked) -> list[str]:
    """The comma-separated plucked passes (from 1) of every row of a boolean array.

    Parameters
    ----------
    plucked : array_like of bool
        (n_cells, n_passes) [ND].

    Returns
    -------
    list of str
        One string per row, e.g. ``"1,3,5"`` ("" if none plucked) [ND].
    """
    P = np.asarray(plucked, dtype=bool)
    if P.shape[0] == 0:
        return []
    rows, inverse = np.unique(P, axis=0, return_inverse=True)
    text = [",".join(str(j + 1) for j in np.flatnonzero(r)) for r in rows]
    return [text[i] for i in np.ravel(inverse)]


def transient_passes(n: int, transient: int) -> int:
    """Passes a pattern skips as transient in a run of n: ``transient``, at most a third."""
    return min(int(transient), n // 3)


# --- the pluck map ---------------------------------------------------------------------------


def grid_cells(omega, w_d) -> tuple[np.ndarray, np.ndarray]:
    """The Cartesian grid as flat cell arrays, omega outer, w_d inner (the row order).

    Any two axes work alike (`grid_map` passes its own); the names are the pluck map's.

    Parameters
    ----------
    omega : array_like of float
        The outer axis [1/T] (flattened).
    w_d : array_like of float
        The inner axis [W] (flattened).

    Returns
    -------
    omega, w_d : numpy.ndarray
        float64, each of length len(omega) x len(w_d): the cells' values [1/T] and [W].
    """
    omega = np.asarray(omega, dtype=np.float64).ravel()
    w_d = np.asarray(w_d, dtype=np.float64).ravel()
    return np.repeat(omega, w_d.size), np.tile(w_d, omega.size)


def chunk_slice(n_cells: int, chunk: int, n_chunks: int) -> slice:
    """Cells of chunk ``chunk`` (0-based) of ``n_chunks`` near-equal contiguous chunks.

    Parameters
    ----------
    n_cells : int
        Cells of the whole map [ND].
    chunk : int
        The chunk, 0 … n_chunks - 1 [ND].
    n_chunks : int
        Chunks of the map [ND].

    Returns
    -------
    slice
        The chunk's rows [ND]; the chunks in order cover 0 … n_cells - 1 once.

    Raises
    ------
    ParameterError
        ``chunk`` outside 0 … n_chunks - 1.
    """
    if not 0 <= chunk < n_chunks:
        raise ParameterError("chunk", chunk, f"must be in 0..{n_chunks - 1}")
    bounds = np.linspace(0, n_cells, n_chunks + 1).round().astype(int)
    return slice(int(bounds[chunk]), int(bounds[chunk + 1]))


def entry_margin(entry_delta, w_d) -> np.ndarray:
    """min over passes 2..N of |entry_delta| / w_d per cell (pass 1, the pluck from rest where
    delta = 0 by construction, is excluded; NaN for a one-pass run).

    Parameters
    ----------
    entry_delta : array_like of float
        (n_cells, n_passes): delta = u - x at each pass's zone entry [W] (NaN ignored).
    w_d : array_like of float
        The overlap of each cell [W].

    Returns
    -------
    numpy.ndarray
        float, (n_cells,): the margin [ND] (NaN if no pass 2..N has a finite entry_delta).
    """
    d = np.abs(np.asarray(entry_delta, dtype=np.float64))[:, 1:]
    w = np.asarray(w_d, dtype=np.float64).reshape(-1, 1)
    if d.shape[1] == 0:
        return np.full(d.shape[0], np.nan)
    with np.errstate(invalid="ignore"):
        return np.nanmin(d / w, axis=1) if np.isfinite(d).any() else np.full(d.shape[0],
                                                                               np.nan)


def cells_table(sim: dict, columns: Mapping, zone: str, transient: int = TRANSIENT,
                fragile_margin: float = FRAGILE_MARGIN) -> pd.DataFrame:
    """One row per cell from `simulate_cells` output; ``columns`` are the leading
    per-cell input columns (e.g. omega, w_d). A cell is ``fragile`` where its
    ``entry_margin`` is below ``fragile_margin``.

    Parameters
    ----------
    sim : dict
        What `simulate_cells` returned [ND].
    columns : mapping
        Column name -> per-cell values, in their own units [1/T, W, ND], written first.
    zone : str
        The contact zone the cells ran in, for the ``zone`` column [ND].
    transient : int, default 10
        Passes the pattern skips [ND] (`classify_patterns`).
    fragile_margin : float, default 2e-3
        The ``entry_margin`` below which a cell is fragile [ND] (`FRAGILE_MARGIN`).

    Returns
    -------
    pandas.DataFrame
        ``columns``, then the map quantities of MAP_COLUMNS [ND]: zone, revolutions,
        plucked_passes, n_plucked, pluck_fraction, pattern, pattern_period (0: none, -1:
        irregular); energy_per_pass and energy_per_pluck [E] (0 if nothing plucked);
        mean_power [E/T]; max_contact_force [W]; max_displacement [W]; efficiency [ND] (NaN
        where plectrum_work <= 0); harvested_energy, plectrum_work, beam_work [E]; t_end [T];
        entry_margin [ND]; fragile (bool).
    """
    plucked = sim["plucked"]
    n, revs = plucked.shape
    n_plucked = plucked.sum(axis=1)
    harvested = sim["harvested_energy"]
    with np.errstate(divide="ignore", invalid="ignore"):
        per_pluck = np.where(n_plucked > 0, harvested / np.maximum(n_plucked, 1), 0.0)
        work = sim["plectrum_work"]
        efficiency = np.where(work > 0, harvested / work, np.nan)
    df = pd.DataFrame({k: np.asarray(v, dtype=np.float64) for k, v in columns.items()})
    df["zone"] = zone
    df["revolutions"] = revs
    df["plucked_passes"] = plucked_pass_strings(plucked)
    df["n_plucked"] = n_plucked.astype(int)
    df["pluck_fraction"] = n_plucked / revs
    patterns, periods = classify_patterns(plucked, transient)
    df["pattern"] = patterns
    df["pattern_period"] = periods.astype(int)
    df["energy_per_pass"] = harvested / revs
    df["energy_per_pluck"] = per_pluck
    df["mean_power"] = harvested / sim["t_end"]
    df["max_contact_force"] = sim["max_contact_force"].max(axis=1)
    df["max_displacement"] = sim["max_displacement"]
    if "max_clamp_curvature" in sim:  # a map given the beam's modes
        df["max_clamp_curvature"] = sim["max_clamp_curvature"]
    df["efficiency"] = efficiency
    df["harvested_energy"] = harvested
    df["plectrum_work"] = sim["plectrum_work"]
    df["beam_work"] = sim["beam_work"]
    df["t_end"] = sim["t_end"]
    margin = entry_margin(sim["entry_delta"], sim["w_d"])
    df["entry_margin"] = margin
    df["fragile"] = margin < fragile_margin
    return df


def axis_values(spec) -> np.ndarray:
    """Grid axis from config: a list of values, or {min, max, n, log} (log: geometric).

    Parameters
    ----------
    spec : sequence of float or mapping
        The values, or a mapping with ``min``, ``max``, ``n`` and optional ``log`` (default
        False), in the axis's own unit [1/T, W, ND].

    Returns
    -------
    numpy.ndarray
        float64: the values, or n points from min to max, linear or geometric, in the
        axis's unit [1/T, W, ND].
    """
    if isinstance(spec, Mapping):
        lo, hi, n = float(spec["min"]), float(spec["max"]), int(spec["n"])
        if spec.get("log", False):
            return np.geomspace(lo, hi, n)
        return np.linspace(lo, hi, n)
    return np.asarray(spec, dtype=np.float64).ravel()


def band_offsets(speed_band: float, band_points: int = DEFAULT_BAND_POINTS) -> np.ndarray:
    """s = numpy.linspace(-b, b, band_points), the relative speed offsets of a band; with an
    odd count the middle one is exactly 0 (the nominal cell itself).

    Parameters
    ----------
    speed_band : float
        The band's relative half-width b [ND], 0 < b < 0.5 (0.05: +-5 %).
    band_points : int, default 9
        Points of the band [ND], >= 2.

    Returns
    -------
    numpy.ndarray
        The offsets s [ND]; a cell runs at omega (1 + s).

    Raises
    ------
    ParameterError
        ``speed_band`` outside (0, 0.5), ``band_points`` not an integer >= 2.
    """
    b = float(speed_band)
    if not (math.isfinite(b) and 0.0 < b < 0.5):
        raise ParameterError("speed_band", speed_band, "must be in (0, 0.5): a relative "
                             "half-width of the speed range, e.g. 0.05 for +-5 %")
    if isinstance(band_points, bool) or int(band_points) != band_points or band_points < 2:
        raise ParameterError("band_points", band_points, "must be an integer >= 2")
    s = np.linspace(-b, b, int(band_points))
    if s.size % 2:
        s[s.size // 2] = 0.0
    return s


def band_summary(df: pd.DataFrame, n_band: int) -> pd.DataFrame:
    """BAND_COLUMNS per cell from a table whose rows are the cells' band points (cell-major,
    ``n_band`` consecutive rows per cell).

    Parameters
    ----------
    df : pandas.DataFrame
        `cells_table` rows of the band points [ND] (mean_power, max_contact_force,
        max_displacement, pluck_fraction are read).
    n_band : int
        Band points per cell [ND].

    Returns
    -------
    pandas.DataFrame
        One row per cell [ND]: band_mean_power and band_min_power [E/T],
        band_max_contact_force [W], band_max_displacement [W], band_min_pluck_fraction [ND].
    """
    def per_cell(col):
        return df[col].to_numpy(dtype=np.float64).reshape(-1, n_band)

    out = pd.DataFrame({
        "band_mean_power": per_cell("mean_power").mean(axis=1),
        "band_min_power": per_cell("mean_power").min(axis=1),
        "band_max_contact_force": per_cell("max_contact_force").max(axis=1),
        "band_max_displacement": per_cell("max_displacement").max(axis=1),
        "band_min_pluck_fraction": per_cell("pluck_fraction").min(axis=1),
    })
    if "max_clamp_curvature" in df:
        out["band_max_clamp_curvature"] = per_cell("max_clamp_curvature").max(axis=1)
    return out


def check_convergence(base: Parameters, cells: Mapping, sim: dict, revolutions: int,
                      zone: str, rtol: float = DEFAULT_RTOL, atol: float = DEFAULT_ATOL,
                      circuit=None, modes=None) -> dict:
    """Recompute every cell independently and compare: exact cells with taylor at rtol 1e-12
    (atol 1e-14), taylor cells with taylor at rtol/100 (atol/100), both in the batch kernel.
    Returns ``converged`` (the same plucked passes and mean_power within CONVERGED_RTOL
    relative) and ``check_mean_power``, per cell.

    Parameters
    ----------
    base : Parameters
        The model the cells change [ND].
    cells : mapping
        The cells, as for `simulate_cells` [W, 1/T, rad, ND].
    sim : dict
        What `simulate_cells` returned for them [ND] (``exact``, ``plucked``,
        ``harvested_energy`` and ``t_end`` are read).
    revolutions : int
        Zone passes per cell [ND].
    zone : str
        The contact zone [ND].
    rtol, atol : float, default 1e-10, 1e-12
        The tolerances the cells ran at [ND] (relative) and [W, W/T, V] (absolute).
    circuit : plectrum.circuits.Circuit, optional
        What the piezo fed [ND]; default the resistor ``base.rho``.
    modes : plectrum.modes.Modes, optional
        The beam's higher modes the cells ran with [ND].

    Returns
    -------
    dict
        ``converged`` (bool, per cell) [ND] and ``check_mean_power`` (per cell) [E/T].
    """
    arrays, n = cell_arrays(cells)
    exact = np.asarray(sim["exact"], dtype=bool)
    check_power = np.full(n, np.nan)
    same = np.zeros(n, dtype=bool)
    for group, (r, a) in ((exact, (1e-12, 1e-14)), (~exact, (rtol / 100.0, atol / 100.0))):
        idx = np.flatnonzero(group)
        if not idx.size:
            continue
        ref = simulate_cells(base, {k: v[idx] for k, v in arrays.items()}, revolutions, zone,
                             method="taylor", rtol=r, atol=a, displacement=False,
                             circuit=circuit, modes=modes)
        check_power[idx] = ref["harvested_energy"] / ref["t_end"]
        same[idx] = (ref["plucked"] == sim["plucked"][idx]).all(axis=1)
    power = sim["harvested_energy"] / sim["t_end"]
    scale = np.maximum(np.abs(power), np.finfo(float).tiny)
    close = np.abs(check_power - power) <= CONVERGED_RTOL * scale
    return {"converged": same & close, "check_mean_power": check_power}


def evaluate_cells(base: Parameters, cells: Mapping, revolutions: int = 30,
                   zone: str = "rising", *, speed_band: float = 0.0,
                   band_points: int = DEFAULT_BAND_POINTS, check: bool = False,
                   transient: int = TRANSIENT, fragile_margin: float = FRAGILE_MARGIN,
                   **kw) -> pd.DataFrame:
    """Map rows (MAP_COLUMNS) for the given cells, through `simulate_cells` (``kw``:
    method, dt_sample, rtol, atol, progress).

    ``speed_band = b > 0`` adds BAND_COLUMNS: every cell also runs at omega (1 + s) for s in
    `band_offsets` (all other fields fixed) and reports the mean and minimum of
    ``mean_power`` and the extremes of the limit quantities over those points (an odd
    ``band_points`` includes s = 0, the nominal cell, which is then not run twice).
    ``check=True`` adds ``converged`` and ``check_mean_power`` (`check_convergence`),
    for the nominal cells and, with a band, ``band_converged``: every band point converged.

    Parameters
    ----------
    base : Parameters
        The model the cells change [ND].
    cells : mapping
        Field name -> per-cell values, as for `simulate_cells` [W, 1/T, rad, ND].
    revolutions : int, default 30
        Zone passes per cell [ND].
    zone : {"rising", "symmetric"}
        The contact zone [ND].
    speed_band : float, default 0
        The band's relative half-width b [ND] (0: no band; else 0 < b < 0.5).
    band_points : int, default 9
        Points of the band [ND].
    check : bool, default False
        Add the convergence columns [ND].
    transient : int, default 10
        Passes the pattern skips [ND].
    fragile_margin : float, default 2e-3
        The entry margin below which a cell is fragile [ND].
    **kw
        `simulate_cells`'s keywords [ND]: method, dt_sample [T], rtol, atol, progress,
        displacement, circuit, modes.

    Returns
    -------
    pandas.DataFrame
        One row per cell, in the cells' order [ND]: the cells' columns and the map
        quantities (`cells_table`: energies [E], mean_power [E/T], forces and
        displacements [W]), with a band the BAND_COLUMNS (`band_summary`), with ``check``
        converged (bool), check_mean_power [E/T] and, with a band, band_converged (bool).

    Raises
    ------
    ParameterError
        A bad band (`band_offsets`) or cell (`simulate_cells`).
    """
    arrays, n = cell_arrays(cells)
    cells = dict(arrays)
    tol = {"rtol": kw.get("rtol", DEFAULT_RTOL), "atol": kw.get("atol", DEFAULT_ATOL),
           "circuit": kw.get("circuit"), "modes": kw.get("modes")}
    if not speed_band:
        sim = simulate_cells(base, cells, revolutions, zone, **kw)
        df = cells_table(sim, cells, zone, transient, fragile_margin)
        if check:
            df = df.assign(**check_convergence(base, cells, sim, revolutions, zone, **tol))
        return df
    s = band_offsets(speed_band, band_points)
    nb = s.size
    omega = np.broadcast_to(arrays.get("omega", np.full(n, base.omega)), (n,))
    band = {k: np.repeat(v, nb) for k, v in arrays.items()}
    band["omega"] = np.repeat(omega, nb) * np.tile(1.0 + s, n)
    sim = simulate_cells(base, band, revolutions, zone, **kw)
    rows = cells_table(sim, band, zone, transient, fragile_margin)
    if nb % 2:
        nominal = rows.iloc[nb // 2::nb].reset_index(drop=True)
        for k, v in arrays.items():  # the cells' own columns, bit for bit
            if k in nominal:
                nominal[k] = v
    else:
        sim0 = simulate_cells(base, cells, revolutions, zone, **kw)
        nominal = cells_table(sim0, cells, zone, transient, fragile_margin)
    out = pd.concat([nominal, band_summary(rows, nb)], axis=1)
    if check:
        ok = check_convergence(base, band, sim, revolutions, zone, **tol)
        conv = ok["converged"].reshape(n, nb)
        if nb % 2:
            out["converged"] = conv[:, nb // 2]
            out["check_mean_power"] = ok["check_mean_power"].reshape(n, nb)[:, nb // 2]
        else:
            out = out.assign(**check_convergence(base, cells, sim0, revolutions, zone, **tol))
        out["band_converged"] = conv.all(axis=1)
    return out


def grid_map(base: Parameters, axes: Mapping, revolutions: int = 30, zone: str = "rising", *,
             chunk: int = 0, n_chunks: int = 1, method: str = DEFAULT_METHOD,
             dt_sample: float = DEFAULT_DT_SAMPLE, transient: int = TRANSIENT,
             single_t_end: float | None = None, progress=False, speed_band: float = 0.0,
             band_points: int = DEFAULT_BAND_POINTS, check: bool = False,
             fragile_margin: float = FRAGILE_MARGIN, **solver) -> pd.DataFrame:
    """Periodic plucking from rest on the Cartesian grid of two parameter axes (``axes``: an
    ordered mapping name -> values, first outer): one row per cell, the two axis columns then
    MAP_COLUMNS' quantities. ``chunk``/``n_chunks`` compute one contiguous part of the rows;
    concatenating all chunks in order gives exactly the unchunked table. ``single_t_end`` adds
    ``single_pluck_energy``, the load energy of one pluck from rest over 0 … single_t_end.
    ``speed_band``, ``band_points``, ``check`` and ``fragile_margin`` as for
    `evaluate_cells`.

    Parameters
    ----------
    base : Parameters
        The model the cells change [ND].
    axes : mapping
        Two entries, field name -> values (first outer), in the fields' units [W, 1/T, ND].
    revolutions : int, default 30
        Zone passes per cell [ND].
    zone : {"rising", "symmetric"}
        The contact zone [ND].
    chunk : int, default 0
        The chunk to compute, 0 … n_chunks - 1 [ND] (`chunk_slice`).
    n_chunks : int, default 1
        Chunks of the grid [ND].
    method : str, default "auto"
        The solver [ND], as for `simulate_cells`.
    dt_sample : float, default 0.1
        Sample step of x for max_displacement [T].
    transient : int, default 10
        Passes the pattern skips [ND].
    single_t_end : float, optional
        End of the single pluck of ``single_pluck_energy`` [T]; default no such column.
    progress : bool or file, default False
        A progress bar [ND].
    speed_band : float, default 0
        The band's relative half-width [ND] (0: no band).
    band_points : int, default 9
        Points of the band [ND].
    check : bool, default False
        Add the convergence columns [ND].
    fragile_margin : float, default 2e-3
        The entry margin below which a cell is fragile [ND].
    **solver
        rtol [ND], atol [W, W/T, V], displacement, circuit [ND]: as for `simulate_cells`.

    Returns
    -------
    pandas.DataFrame
        The chunk's rows [ND]: the two axis columns, single_pluck_energy [E] if asked for,
        then as for `evaluate_cells`.

    Raises
    ------
    ParameterError
        A bad chunk (`chunk_slice`), band or cell (`evaluate_cells`).
    """
    (a_name, a_vals), (b_name, b_vals) = list(axes.items())
    a, b = grid_cells(a_vals, b_vals)
    sl = chunk_slice(a.size, chunk, n_chunks)
    cells = {a_name: a[sl], b_name: b[sl]}
    df = evaluate_cells(base, cells, revolutions, zone, speed_band=speed_band,
                        band_points=band_points, check=check, transient=transient,
                        fragile_margin=fragile_margin, method=method, dt_sample=dt_sample,
                        progress=progress, **solver)
    if single_t_end is not None:
        df.insert(2, "single_pluck_energy", single_energy(base, cells, single_t_end))
    return df


def pluck_map(params: Parameters, omega, w_d, revolutions: int = 30, zone: str = "rising", *,
              speed_band: float = 0.0, band_points: int = DEFAULT_BAND_POINTS,
              **kw) -> pd.DataFrame:
    """The pluck map (docs/architecture.md, "Design maps"): periodic plucking from rest on the grid
    omega x w_d, one row per cell (MAP_COLUMNS), omega outer and w_d inner; a cell equals
    ``periodic_pluck(params.replace(omega=.., w_d=..), revolutions=.., zone=..)``.
    ``speed_band = b > 0`` adds BAND_COLUMNS (``band_mean_power``, ``band_min_power``, ...:
    the cell at omega (1 + s), s in linspace(-b, b, band_points)). Other keywords as for
    `grid_map` (chunk, n_chunks, method, dt_sample, transient, progress, check,
    fragile_margin).

    Parameters
    ----------
    params : Parameters
        The model [ND].
    omega : array_like of float
        Rotation rates, the outer axis [1/T].
    w_d : array_like of float
        Overlaps, the inner axis [W].
    revolutions : int, default 30
        Zone passes per cell [ND].
    zone : {"rising", "symmetric"}
        The contact zone [ND].
    speed_band : float, default 0
        The band's relative half-width b [ND] (0: no band).
    band_points : int, default 9
        Points of the band [ND].
    **kw
        `grid_map`'s other keywords [ND].

    Returns
    -------
    pandas.DataFrame
        One row per cell [ND]: omega [1/T], w_d [W], then as for `evaluate_cells`.
    """
    return grid_map(params, {"omega": omega, "w_d": w_d}, revolutions, zone,
                    speed_band=speed_band, band_points=band_points, **kw)


def refine_intervals(df: pd.DataFrame, axis: str = "omega", by=("zone", "w_d"),
                     factor: int = 10) -> pd.DataFrame:
    """The points to add between neighbouring grid cells along ``axis`` whose plucked passes
    differ (a stripe edge, where the pluck pattern changes on a finer scale than the grid):
    the ``factor - 1`` interior points of a ``factor`` times finer grid in each such interval.
    Returns one row per point: the ``by`` columns and ``axis``.

    Parameters
    ----------
    df : pandas.DataFrame
        A map [ND] with the ``by`` columns, ``axis`` and plucked_passes.
    axis : str, default "omega"
        The column to refine along [ND].
    by : sequence of str, default ("zone", "w_d")
        The columns that fix one line of the grid [ND].
    factor : int, default 10
        How many times finer [ND].

    Returns
    -------
    pandas.DataFrame
        One row per new point [ND]: the ``by`` values and ``axis`` in its unit (omega: [1/T]).
    """
    rows = []
    for key, g in df.groupby(list(by), sort=False):
        g = g.sort_values(axis)
        a = g[axis].to_numpy()
        changes = g["plucked_passes"].to_numpy()
        edge = np.flatnonzero(changes[1:] != changes[:-1])
        if not edge.size:
            continue
        frac = np.arange(1, factor) / factor
        pts = (a[edge, None] + (a[edge + 1] - a[edge])[:, None] * frac[None, :]).ravel()
        keys = dict(zip(by, key if isinstance(key, tuple) else (key,), strict=True))
        rows.append(pd.DataFrame({**keys, axis: pts}))
    cols = [*by, axis]
    return pd.concat(rows, ignore_index=True) if rows else pd.DataFrame(columns=cols)


def refine_map(base: Parameters, df: pd.DataFrame, revolutions: int = 30, factor: int = 10,
               **kw) -> pd.DataFrame:
    """Map rows (``refined`` = True) at the interior points of a ``factor`` times finer omega
    grid wherever neighbouring cells of the pluck map ``df`` differ in their plucked passes
    (`refine_intervals`), per zone; ``kw`` as for `evaluate_cells`. The best cell
    of the map with its refinement is within 1 % of the best of the finer grid (the stripes'
    edges are resolved where the power jumps; between equal neighbours it is smooth:
    tests/test_robust_design.py checks it on a map).

    Parameters
    ----------
    base : Parameters
        The model of the map [ND].
    df : pandas.DataFrame
        The pluck map [ND] (zone, w_d, omega, plucked_passes are read).
    revolutions : int, default 30
        Zone passes per cell [ND].
    factor : int, default 10
        How many times finer [ND].
    **kw
        `evaluate_cells`'s keywords [ND].

    Returns
    -------
    pandas.DataFrame
        The new rows [ND], as for `evaluate_cells` (omega [1/T], w_d [W], ...), with
        ``refined`` = True; none if no neighbours differ.
    """
    pts = refine_intervals(df, "omega", ("zone", "w_d"), factor)
    parts = []
    for zone, g in pts.groupby("zone", sort=False):
        cells = {"omega": g["omega"].to_numpy(), "w_d": g["w_d"].to_numpy()}
        parts.append(evaluate_cells(base, cells, revolutions, zone, **kw))
    if not parts:
        return df.iloc[:0].assign(refined=pd.Series(dtype=bool))
    out = pd.concat(parts, ignore_index=True)
    out["refined"] = True
    return out


def point_table(base: Parameters, points, revolutions: int = 30, zones=("rising",),
                **kw) -> pd.DataFrame:
    """Map rows at given (omega, w_d) points (not a grid), for each zone: e.g. the paper's
    rotation rates exactly, which a map grid need not contain.

    Parameters
    ----------
    base : Parameters
        The model [ND].
    points : array_like of float
        (omega [1/T], w_d [W]) pairs, reshaped to (n, 2).
    revolutions : int, default 30
        Zone passes per cell [ND].
    zones : sequence of str, default ("rising",)
        The contact zones to run [ND].
    **kw
        ``transient`` [ND] (default 10) and `simulate_cells`'s keywords [ND].

    Returns
    -------
    pandas.DataFrame
        `cells_table` rows [ND], zone-major: omega [1/T], w_d [W], then the map quantities
        (the default fragile margin).
    """
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    cells = {"omega": pts[:, 0], "w_d": pts[:, 1]}
    transient = kw.pop("transient", TRANSIENT)
    return pd.concat([cells_table(simulate_cells(base, cells, revolutions, z, **kw), cells, z,
                                  transient) for z in zones], ignore_index=True)


def gather(chunks) -> pd.DataFrame:
    """The chunk tables of one map, in chunk order, as one table (fresh row index).

    Parameters
    ----------
    chunks : iterable of pandas.DataFrame
        The chunks' tables, in chunk order [ND].

    Returns
    -------
    pandas.DataFrame
        The map [ND], its columns in their own units.
    """
    return pd.concat(list(chunks), ignore_index=True)


def optimum_per_overlap(df: pd.DataFrame, quantity: str = "mean_power",
                        every_pass: bool = False) -> pd.DataFrame:
    """For each w_d (and zone) the omega that maximises ``quantity`` (optionally among the cells
    where every pass plucks).

    Parameters
    ----------
    df : pandas.DataFrame
        A pluck map [ND] (zone, w_d, omega, ``quantity``, pattern, pluck_fraction).
    quantity : str, default "mean_power"
        The column to maximise [ND].
    every_pass : bool, default False
        Only cells with pluck_fraction 1 [ND].

    Returns
    -------
    pandas.DataFrame
        One row per (zone, w_d) [ND]: zone, w_d [W], omega_opt [1/T], ``quantity`` in its
        unit (mean_power: [E/T]), pattern, pluck_fraction.
    """
    d = df[df["pluck_fraction"] == 1.0] if every_pass else df
    idx = d.groupby(["zone", "w_d"])[quantity].idxmax()
    out = d.loc[idx.to_numpy(), ["zone", "w_d", "omega", quantity, "pattern",
                                  "pluck_fraction"]]
    return out.rename(columns={"omega": "omega_opt"}).reset_index(drop=True)


# --- load and coupling ------------------------------------------------------------------------


def single_energy(base: Parameters, cells: Mapping, t_end: float) -> np.ndarray:
    """Harvested energy of one pluck from rest over 0 … t_end per cell (single_pluck at the
    cell's own speed R omega): the exact linear path when gamma = 0 and the closed form is
    accurate, taylor otherwise.

    Parameters
    ----------
    base : Parameters
        The model the cells change [ND].
    cells : mapping
        Field name -> per-cell values, as for `simulate_cells` [W, 1/T, rad, ND].
    t_end : float
        End of each pluck [T].

    Returns
    -------
    numpy.ndarray
        float, (n_cells,): the load energy of each pluck [E].
    """
    from ..kernels import exact

    arrays, n = cell_arrays(cells)
    out = np.empty(n)
    for i in range(n):
        p = base.replace(**{k: float(a[i]) for k, a in arrays.items()})
        if p.gamma == 0.0 and _closed_form_accurate(p, {}, 1)[0]:
            row = exact.sweep(p, [p.plucking_speed], [p.w_d], t_end=t_end)
            out[i] = row["harvested_energy"].iloc[0]
        else:
            out[i] = single_pluck(p, t_end=t_end, n_samples=2,
                                  method="taylor").harvested_energy
    return out


def load_coupling_map(base: Parameters, rho, theta_e, revolutions: int = 30,
                      zone: str = "rising", t_single: float = 2000.0, **kw) -> pd.DataFrame:
    """rho x theta_e at base's omega and w_d: single-pluck energy (from rest, over t_single)
    and the periodic map columns.

    Parameters
    ----------
    base : Parameters
        The model [ND].
    rho : array_like of float
        Loads rho, the outer axis [ND].
    theta_e : array_like of float
        Couplings theta_e, the inner axis [ND].
    revolutions : int, default 30
        Zone passes per cell [ND].
    zone : {"rising", "symmetric"}
        The contact zone [ND].
    t_single : float, default 2000
        End of the single pluck [T].
    **kw
        `grid_map`'s keywords [ND].

    Returns
    -------
    pandas.DataFrame
        One row per cell [ND]: rho, theta_e, single_pluck_energy [E], then as for
        `evaluate_cells`.
    """
    return grid_map(base, {"rho": rho, "theta_e": theta_e}, revolutions, zone,
                    single_t_end=t_single, **kw)


def optimal_rho(df: pd.DataFrame, quantity: str) -> pd.DataFrame:
    """For each theta_e the rho that maximises ``quantity``.

    Parameters
    ----------
    df : pandas.DataFrame
        A load-coupling map [ND] (`load_coupling_map`).
    quantity : str
        The column to maximise [ND] (e.g. mean_power, single_pluck_energy).

    Returns
    -------
    pandas.DataFrame
        One row per theta_e [ND]: theta_e, rho_opt, ``quantity`` in its unit ([E] or [E/T]).
    """
    idx = df.groupby("theta_e")[quantity].idxmax()
    return (df.loc[idx.to_numpy(), ["theta_e", "rho", quantity]]
            .rename(columns={"rho": "rho_opt"}).reset_index(drop=True))


def si_load_speed_map(base: Parameters, table: str, loads_kohm, rpm, revolutions: int = 30,
                      zone: str = "rising", length_scale: float = 1e-4, **kw) -> pd.DataFrame:
    """The Table ``table`` harvester (its theta_e; rho from the load) with base's plectrum
    (R and w_d in units of ``length_scale``, kappa and eta as base's): mean power in uW and
    energy per pluck in uJ over load (kOhm) x rotation speed (rpm).

    The model is `plectrum.physical.si_model`'s (base's plectra included).

    Parameters
    ----------
    base : Parameters
        The plectrum, damping and nonlinearity [ND].
    table : str
        The harvester, as for `plectrum.physical.harvester` [ND] (e.g. "1", "A1").
    loads_kohm : array_like of float
        Load resistances, the outer axis [kΩ].
    rpm : array_like of float
        Rotation speeds, the inner axis [rpm].
    revolutions : int, default 30
        Zone passes per cell [ND].
    zone : {"rising", "symmetric"}
        The contact zone [ND].
    length_scale : float, default 1e-4
        The length scale W [m].
    **kw
        `simulate_cells`'s keywords [ND].

    Returns
    -------
    pandas.DataFrame
        One row per (load, rpm) [ND]: load_kohm [kΩ], rpm [rpm], omega [1/T], rho and
        theta_e [ND], radius_mm and overlap_mm [mm], pattern, pluck_fraction [ND],
        mean_power_uw [µW], energy_per_pluck_uj [µJ] (0 if nothing plucked),
        max_displacement_mm [mm].
    """
    from ..physical import si_model

    rows = []
    loads_kohm = np.asarray(loads_kohm, dtype=np.float64)
    rpm = np.asarray(rpm, dtype=np.float64)
    for load in loads_kohm:
        p, sc = si_model(table, base, load_ohm=load * 1e3, length_scale=length_scale)
        omega = rpm * 2.0 * math.pi / 60.0 * sc.T  # Omega / omega_n
        sim = simulate_cells(p, {"omega": omega}, revolutions, zone, **kw)
        df = cells_table(sim, {"omega": omega}, zone)
        energy_uj = sc.energy(df["harvested_energy"].to_numpy(), p.rho, p.theta_e) * 1e6
        rows.append(pd.DataFrame({
            "load_kohm": load, "rpm": rpm, "omega": omega, "rho": p.rho,
            "theta_e": p.theta_e, "radius_mm": p.R * length_scale * 1e3,
            "overlap_mm": p.w_d * length_scale * 1e3, "pattern": df["pattern"],
            "pluck_fraction": df["pluck_fraction"],
            "mean_power_uw": energy_uj / (df["t_end"].to_numpy() * sc.T),
            "energy_per_pluck_uj": energy_uj / np.maximum(df["n_plucked"].to_numpy(), 1),
            "max_displacement_mm": df["max_displacement"] * length_scale * 1e3,
        }))
    return pd.concat(rows, ignore_index=True)


# --- nonlinearity -----------------------------------------------------------------------------


def gamma_single(base: Parameters, gammas, t_end: float = 2000.0) -> pd.DataFrame:
    """Single plucks (taylor) at base's speed and overlap against gamma: energy per pluck,
    separation time, contact end, impulse, max force.

    Parameters
    ----------
    base : Parameters
        The model [ND].
    gammas : array_like of float
        Cubic stiffnesses gamma [1/W^2].
    t_end : float, default 2000
        End of each pluck [T].

    Returns
    -------
    pandas.DataFrame
        One row per gamma [ND]: gamma [1/W^2], energy_per_pluck [E], separation_time [T],
        contact_end (name), impulse [W/T], max_contact_force [W].
    """
    rows = []
    for g in np.asarray(gammas, dtype=np.float64):
        r = single_pluck(base.replace(gamma=float(g)), t_end=t_end, n_samples=2,
                         method="taylor")
        rows.append({"gamma": float(g), "energy_per_pluck": r.harvested_energy,
                     "separation_time": r.separation_time, "contact_end": r.contact_end,
                     "impulse": r.impulse, "max_contact_force": r.max_contact_force})
    return pd.DataFrame(rows)


def gamma_map(base: Parameters, gammas, omega, revolutions: int = 30, zone: str = "rising",
              **kw) -> pd.DataFrame:
    """Pluck pattern and power over gamma x omega at base's overlap (taylor).

    Parameters
    ----------
    base : Parameters
        The model [ND].
    gammas : array_like of float
        Cubic stiffnesses, the outer axis [1/W^2].
    omega : array_like of float
        Rotation rates, the inner axis [1/T].
    revolutions : int, default 30
        Zone passes per cell [ND].
    zone : {"rising", "symmetric"}
        The contact zone [ND].
    **kw
        `grid_map`'s keywords [ND]; ``method`` overrides taylor.

    Returns
    -------
    pandas.DataFrame
        One row per cell [ND]: gamma [1/W^2], omega [1/T], then as for `evaluate_cells`.
    """
    return grid_map(base, {"gamma": gammas, "omega": omega}, revolutions, zone,
                    **{"method": "taylor", **kw})


def write_gathered(chunks, meta: Mapping, path) -> None:
    """Write the gathered map with the chunks' shared provenance (chunk numbers dropped, so
    the file is the same bytes for any number of chunks).

    Parameters
    ----------
    chunks : iterable of pandas.DataFrame
        The chunks' tables, in chunk order [ND].
    meta : mapping
        A chunk's provenance [ND] (`plectrum.tables.read_table`); its params and method are
        written as such, the rest but chunk, n_chunks and plectrum_version as extra keys.
    path : str or os.PathLike
        The file, .parquet or .csv [ND].

    Returns
    -------
    None
        Nothing [ND]; the table is written to ``path`` (`plectrum.tables.write_table`).
    """
    from ..tables import write_table

    extra = {k: v for k, v in meta.items()
             if k not in ("chunk", "n_chunks", "params", "method", "plectrum_version")}
    write_table(gather(chunks), path, params=meta.get("params"), method=meta.get("method"),
                extra=extra)
