"""Result objects of the drivers and the tables built from a run's kernel output.

`plectrum.kernels.trajectory.Trajectory` holds what one run returned (sample and event
arrays); `SinglePluck` and `PeriodicPluck` add the summaries the CLI and the
workflow report, in the vocabulary of `plectrum.vocabulary`. pandas tables are built on
demand.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import pandas as pd

from .kernels.columns import (
    EV_IMPULSE,
    EV_KIND,
    EV_MAX_FORCE,
    EV_PASS,
    EV_T,
    EV_V,
    EV_WORK,
    EV_X,
    EV_Y,
)
from .kernels.contact import (
    CONDUCTION_END,
    CONDUCTION_START,
    CONTACT_GEOMETRIC,
    CONTACT_LOSS,
    CONTACT_START,
    EVENT_NAMES,
    SWITCH,
)
from .kernels.passes import release_spring_energy
from .kernels.trajectory import Trajectory, series_table
from .parameters import Parameters

__all__ = ["EPISODE_COLUMNS", "PeriodicPluck", "SinglePluck", "Trajectory", "contact_episodes",
           "release_mode_energies", "series_table"]


CIRCUIT_EVENTS = (CONDUCTION_START, CONDUCTION_END, SWITCH)

EPISODE_COLUMNS = ("pass", "contact_start", "separation_time", "contact_end", "impulse",
                   "max_contact_force", "beam_work", "plectrum_work", "release_x", "release_v",
                   "release_y")


def contact_episodes(events: np.ndarray, params: Parameters) -> dict:
    """Contact episodes from an event log, as a dict of numpy columns (EPISODE_COLUMNS; the
    vocabulary of docs/architecture.md): the pass (from 1), start and end times, how the
    contact ended, its impulse, peak force, the work on the beam and by the plectrum
    (`plectrum.kernels.passes`) and the state at release.

    Each contact start is paired with the next contact end (loss or geometric); a start
    without an end is dropped.

    Parameters
    ----------
    events : numpy.ndarray
        An event log, (n_events, len(EVENT_COLUMNS)) as a `Trajectory` holds it [ND]: kind,
        time [T], pass index, state [W, W/T, V] and running quadratures [W/T, E].
    params : Parameters
        The model that ran [ND] (for the spring energy kappa delta^2 / 2 at a geometric
        release).

    Returns
    -------
    dict
        EPISODE_COLUMNS -> arrays, one entry per episode: pass (int, from 1) [ND],
        contact_start and separation_time [T], contact_end [ND] ("loss" or "geometric"),
        impulse [W/T], max_contact_force [W], beam_work and plectrum_work [E], release_x [W],
        release_v [W/T], release_y [V].
    """
    kinds = events[:, EV_KIND].astype(int)
    starts = np.flatnonzero(kinds == CONTACT_START)
    ends = np.flatnonzero((kinds == CONTACT_LOSS) | (kinds == CONTACT_GEOMETRIC))
    ends = ends[: len(starts)]  # the loop pairs every start with the next end
    starts = starts[: len(ends)]
    e, b = events[ends], events[starts]
    beam_work = e[:, EV_WORK] - b[:, EV_WORK]
    p = params.kernel_array()
    spring = np.array([release_spring_energy(r[EV_T], r[EV_X], p) if k == CONTACT_GEOMETRIC
                       else 0.0 for r, k in zip(e, kinds[ends], strict=True)])
    return {
        "pass": e[:, EV_PASS].astype(int) + 1,
        "contact_start": b[:, EV_T],
        "separation_time": e[:, EV_T],
        "contact_end": np.array([EVENT_NAMES[k] for k in kinds[ends]], dtype=object),
        "impulse": e[:, EV_IMPULSE] - b[:, EV_IMPULSE],
        "max_contact_force": e[:, EV_MAX_FORCE],
        "beam_work": beam_work,
        "plectrum_work": beam_work + spring,
        "release_x": e[:, EV_X],
        "release_v": e[:, EV_V],
        "release_y": e[:, EV_Y],
    }


class CircuitResult:
    """What every result says about its circuit (`plectrum.circuits`)."""

    @property
    def circuit(self):
        """The circuit that loaded the piezo (``Resistor(params.rho)`` unless one was given)."""
        from .circuits import Resistor

        c = self.trajectory.circuit
        return Resistor(self.params.rho) if c is None else c

    @property
    def circuit_loss(self) -> float:
        """Energy the circuit dissipated (diodes, the SSHI inversion, an SECE extraction's
        inefficiency); 0 for the resistor, whose every joule is harvested."""
        state = self.trajectory.circuit_state
        return float(state["loss"]) if self.trajectory.with_circuit else 0.0

    @property
    def electrical_state(self) -> dict:
        """The final electrical state: piezo voltage y, the circuit phase (0 blocked, +1 / -1
        conducting on that side; 0 for the resistor) and, with a storage capacitor, its
        voltage y_s (``storage_voltage``) and energy c_s y_s^2 / (2 theta_e)
        (``stored_energy``)."""
        from .circuits import stored_energy

        y = float(self.trajectory.final_state[2])
        state = self.trajectory.circuit_state or {}
        out = {"y": y, "circuit_phase": int(state.get("phase", 0.0))
               if self.trajectory.with_circuit else 0}
        if self.circuit.name == "storage":
            ys = float(state["ys0"])
            out["storage_voltage"] = ys
            out["stored_energy"] = float(stored_energy(self.circuit, ys, self.params.theta_e))
        return out

    @property
    def circuit_events(self) -> pd.DataFrame:
        """The circuit's event log: conduction starts and ends and switches, with the state,
        the harvested energy and the circuit loss at each (empty for the resistor)."""
        ev = self.trajectory.event_table
        return ev[ev["kind"].isin(CIRCUIT_EVENTS)].reset_index(drop=True)

    def circuit_summary(self) -> dict:
        """The circuit's keys of ``summary()`` (none for the resistor: its summary is the
        paper's model's, unchanged)."""
        if self.circuit.is_resistor:
            return {}
        out = {"circuit": self.circuit.as_dict(), "circuit_loss": self.circuit_loss}
        out.update(self.electrical_state)
        out["circuit_events"] = int(len(self.circuit_events))
        return out


@dataclass
class SinglePluck(CircuitResult):
    """A single pluck from rest; tau = 0 at first contact (u = 0, rising).

    Attributes
    ----------
    params : Parameters
        The model at the pluck's speed [ND].
    speed : float
        Plucking speed v_p = R omega [W/T].
    method : str
        The solver that ran it [ND].
    trajectory : Trajectory
        The kernel's raw arrays [ND]: samples, events, final state.
    episode_columns : dict
        The contact episodes as columns [ND] (``episodes`` as a table).
    separation_time : float
        End of the last contact episode [T].
    contact_end : str
        How it ended [ND]: ``"loss"`` (delta fell to 0) or ``"geometric"`` (zone exit).
    impulse : float
        Linear impulse of the plectrum, int f dt [W/T] (force in units of k W times T).
    release_state : tuple of float
        (x [W], x' [W/T], y [V]) when the last contact ended.
    max_contact_force : float
        Peak contact force kappa delta [W] (in units of the modal stiffness times W).
    rms_voltage : float
        RMS of y over ``rms_window`` [V]; NaN with a circuit other than the resistor.
    rms_window : tuple of float
        (a, b) of the RMS [T].
    harvested_energy : float
        Energy into the circuit's sink over the run [E].
    stats : dict
        Solver statistics [ND] (steps, rejected steps; mdtm's error estimate).
    """

    params: Parameters
    speed: float
    method: str
    trajectory: Trajectory
    episode_columns: dict
    separation_time: float
    contact_end: str  # "loss" or "geometric"
    impulse: float
    release_state: tuple
    max_contact_force: float
    rms_voltage: float
    rms_window: tuple
    harvested_energy: float
    stats: dict = field(default_factory=dict)

    @property
    def series(self) -> pd.DataFrame:
        """The sampled series (``Trajectory.series``): t [T], x [W], v [W/T], y [V], u [W],
        force [W], power [E/T], cumulative impulse [W/T] and harvested_energy [E] (with a
        circuit other than the resistor: circuit_loss [E] instead of power)."""
        return self.trajectory.series

    @cached_property
    def episodes(self) -> pd.DataFrame:
        """The contact episodes as a table, one row per episode (EPISODE_COLUMNS)."""
        return pd.DataFrame(self.episode_columns, columns=list(EPISODE_COLUMNS))

    @property
    def contact_start(self) -> float:
        """Start of the first contact episode [T]."""
        return float(self.episode_columns["contact_start"][0])

    def summary(self) -> dict:
        """The CLI's JSON keys (docs/architecture.md)."""
        return {
            "separation_time": self.separation_time,
            "contact_end": self.contact_end,
            "impulse": self.impulse,
            "release_displacement": self.release_state[0],
            "release_velocity": self.release_state[1],
            "max_contact_force": self.max_contact_force,
            "rms_voltage": self.rms_voltage,
            "rms_window": list(self.rms_window),
            "harvested_energy": self.harvested_energy,
        } | _circuit_keys(self) | _mode_keys(self)


@dataclass
class PeriodicPluck(CircuitResult):
    """Periodic plucking from rest: series, the per-pass table and the contact episodes.

    Attributes
    ----------
    params : Parameters
        The model [ND].
    zone : str
        The contact zone [ND]: ``"rising"`` (eq. 24) or ``"symmetric"`` (eq. 25).
    method : str
        The solver that ran it [ND].
    trajectory : Trajectory
        The kernel's raw arrays [ND].
    passes : pandas.DataFrame
        One row per pass, numbered from 1 [ND]: plucked, impulse [W/T], harvested energy [E]
        and the rest of docs/architecture.md, "Vocabulary".
    episodes : pandas.DataFrame
        One row per contact episode [ND]: start and separation time [T], impulse [W/T].
    rms_voltage : float
        RMS of y over the run [V]; NaN with a circuit other than the resistor.
    harvested_energy : float
        Energy into the circuit's sink over the run [E].
    stats : dict
        Solver statistics and the run's end ``t_end`` [T].
    """

    params: Parameters
    zone: str
    method: str
    trajectory: Trajectory
    passes: pd.DataFrame
    episodes: pd.DataFrame
    rms_voltage: float
    harvested_energy: float
    stats: dict = field(default_factory=dict)

    @property
    def series(self) -> pd.DataFrame:
        """The sampled series (``Trajectory.series``), every ``dt_sample`` and at t_end."""
        return self.trajectory.series

    @property
    def plucked_passes(self) -> list[int]:
        """The passes (from 1) in which the plectrum plucked."""
        return [int(r) for r in self.passes.loc[self.passes["plucked"], "pass"]]

    @property
    def revolutions(self) -> pd.DataFrame:
        """Deprecated name of ``passes`` (kept for one release)."""
        warnings.warn("PeriodicPluck.revolutions is now PeriodicPluck.passes",
                      DeprecationWarning, stacklevel=2)
        return self.passes

    @property
    def plucked_revolutions(self) -> list[int]:
        """Deprecated name of ``plucked_passes`` (kept for one release)."""
        warnings.warn("PeriodicPluck.plucked_revolutions is now PeriodicPluck.plucked_passes",
                      DeprecationWarning, stacklevel=2)
        return self.plucked_passes

    def summary(self) -> dict:
        """The CLI's JSON keys (docs/cli.md). ``plucked_revolutions`` and ``revolutions`` are
        the former names of ``plucked_passes`` and ``passes``, kept for one release."""
        plucked = self.passes[self.passes["plucked"]]
        return {
            "plucked_passes": self.plucked_passes,
            "impulses": [float(i) for i in plucked["impulse"]],
            "rms_voltage": self.rms_voltage,
            "harvested_energy": self.harvested_energy,
            "passes": int(len(self.passes)),
            "plucked_revolutions": self.plucked_passes,
            "revolutions": int(len(self.passes)),
        } | _circuit_keys(self) | _mode_keys(self)


def release_mode_energies(result) -> list[float]:
    """Each mode's energy (q_i'^2 + Omega_i^2 q_i^2) / 2 when the run's last contact
    episode ended (`plectrum.modes.mode_energies`).

    Parameters
    ----------
    result : SinglePluck or PeriodicPluck
        A run given ``modes`` [ND].

    Returns
    -------
    list of float
        One energy per mode, mode 1 first [E]; empty without a contact episode.
    """
    from .kernels.columns import N_EVENT_COLS
    from .modes import mode_energies

    traj = result.trajectory
    kinds = traj.events[:, EV_KIND].astype(int)
    ends = np.flatnonzero((kinds == CONTACT_LOSS) | (kinds == CONTACT_GEOMETRIC))
    if not ends.size:
        return []
    row = traj.events[ends[-1]]
    extra = traj.modal_columns(row[None, :], N_EVENT_COLS)[0]
    return [float(e) for e in mode_energies(row[EV_X], row[EV_V], extra, traj.modes,
                                            result.params.gamma)]


def _mode_keys(result) -> dict:
    """A summary's keys of the beam's modes (a run given ``modes``; none for the paper's
    model): the mode count, the largest clamp curvature of the run (sum c_i q_i, in mode 1's
    units per tip deflection [W], tracked on the dense output by the event loop) and each
    mode's energy at the last release [E]."""
    traj = result.trajectory
    if traj.modes is None:
        return {}
    return {"modes": traj.n_modes, "max_clamp_curvature": traj.max_clamp_curvature,
            "mode_energies_at_release": release_mode_energies(result)}


def _circuit_keys(result) -> dict:
    """A summary's circuit keys; a circuit other than the resistor has no load RMS voltage."""
    keys = result.circuit_summary()
    if not result.circuit.is_resistor:
        keys["rms_voltage"] = None
    return keys
