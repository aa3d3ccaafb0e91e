"""What one run of a kernel returned: sample and event arrays, and their tables.

Every method's driver (the event loop for rk and taylor, `plectrum.kernels.exact`,
`plectrum.kernels.mdtm`) returns a `Trajectory`; the column layout of its arrays
is `plectrum.kernels.columns`, the names of its tables `plectrum.vocabulary`.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import pandas as pd

from ..parameters import Parameters
from .columns import (
    CIRCUIT_EVENT_COLUMNS,
    CIRCUIT_SAMPLE_COLUMNS,
    EV_V,
    EV_X,
    EVENT_COLUMNS,
    N_EVENT_COLS,
    N_SAMPLE_COLS,
    S_V,
    S_X,
    SAMPLE_COLUMNS,
)
from .contact import EVENT_NAMES, plectrum_displacement
from .metrics import load_power

__all__ = ["Trajectory", "series_table"]


@dataclass
class Trajectory:
    """Raw output of one event-loop run: numpy arrays; pandas tables built on demand.

    Attributes
    ----------
    params : Parameters
        The model of the run [ND].
    method : str
        The method that computed it ("rk", "taylor", "exact", "mdtm") [ND].
    t : numpy.ndarray
        Sample times [T].
    samples : numpy.ndarray
        One row per sample time, columns ``columns.SAMPLE_COLUMNS`` [ND]: x [W], v [W/T],
        y [V], force [W], impulse [W/T], harvested_energy [E], circuit_loss [E] and
        storage_voltage [V] (the last two NaN where the circuit has none); with higher
        modes their (q_i [W], q_i' [W/T]) follow.
    events : numpy.ndarray
        The event log, columns ``columns.EVENT_COLUMNS`` [ND]: kind, t [T], pass_index, the
        state, impulse [W/T], work, dissipated and harvested energy [E], max_force [W]; with
        higher modes their (q_i, q_i') follow.
    final_state : numpy.ndarray
        The state at t_end [ND]: x [W], v [W/T], y [V], impulse [W/T], work, dissipation and
        harvested energy [E], then the higher modes' (q_i, q_i').
    t_end : float
        End of the run [T].
    n_steps : int
        Accepted steps [ND] (0 for the closed-form methods).
    n_rejected : int
        Rejected steps [ND] (0 for the closed-form methods).
    closed_forms : dict, optional
        mdtm only: the phases' ``ClosedForm`` objects [ND].
    circuit : plectrum.circuits.Circuit, optional
        The circuit that loaded the piezo [ND] (None: the resistor ``params.rho``).
    circuit_state : dict, optional
        The final ``kernels.circuit`` state by field name [ND] (event loop and exact
        circuit runs).
    modes : plectrum.modes.Modes, optional
        The beam's higher modes the run integrated [ND] (None: the paper's one mode); its
        tables then add every mode's q_i, q_i' and the clamp curvature.
    max_clamp_curvature : float, optional
        With modes: the largest |sum c_i q_i| over the run [W], tracked by the event loop on
        every step's dense output (not on the samples).
    """

    params: Parameters
    method: str
    t: np.ndarray  # sample times
    samples: np.ndarray  # columns columns.SAMPLE_COLUMNS
    events: np.ndarray  # columns columns.EVENT_COLUMNS
    final_state: np.ndarray
    t_end: float
    n_steps: int
    n_rejected: int
    closed_forms: dict | None = None  # mdtm only: the phases' ClosedForm objects
    circuit: object = None  # the plectrum.circuits circuit (None: the resistor params.rho)
    circuit_state: dict | None = None  # the final kernels.circuit state (event loop only)
    modes: object = None  # the beam's higher modes (plectrum.modes.Modes; None: one mode)
    max_clamp_curvature: float | None = None  # with modes: max |sum c_i q_i| over the run

    @property
    def n_modes(self) -> int:
        """The beam modes the run integrated (1: the paper's model)."""
        return 1 if self.modes is None else self.modes.n_modes

    def modal_columns(self, table: np.ndarray, base: int) -> np.ndarray:
        """The higher modes' (q_i, q_i') columns of a sample or event array whose own
        columns end at ``base`` (N_SAMPLE_COLS, N_EVENT_COLS): (rows, 2 (N - 1))."""
        return table[:, base:base + 2 * (self.n_modes - 1)]

    @property
    def with_circuit(self) -> bool:
        """A circuit other than the resistor loaded the piezo."""
        return self.circuit is not None and not self.circuit.is_resistor

    @property
    def with_storage(self) -> bool:
        """The circuit has a storage capacitor (its voltage is a column)."""
        return self.circuit is not None and self.circuit.name == "storage"

    @cached_property
    def series(self) -> pd.DataFrame:
        """t, x, v, y, u, force, power, impulse, harvested_energy (cumulative impulse and
        harvested energy). With a circuit other than the resistor: no ``power`` (the sink's
        power is not a function of y), and ``circuit_loss`` instead (and ``storage_voltage``
        with a storage capacitor)."""
        table = series_table(self.params, self.t, self.samples[:, :N_SAMPLE_COLS],
                             self.with_circuit, self.with_storage)
        if self.modes is not None:
            _add_modes(table, self.samples[:, S_X], self.samples[:, S_V],
                       self.modal_columns(self.samples, N_SAMPLE_COLS), self.modes)
        return table

    @cached_property
    def event_table(self) -> pd.DataFrame:
        """One row per event: kind (code) and event (name), t, pass (from 1), the state and
        its running quadratures, and the peak force of the episode an end event closes."""
        ev = pd.DataFrame(self.events[:, :N_EVENT_COLS], columns=list(EVENT_COLUMNS))
        if not self.with_circuit:
            ev = ev.drop(columns=list(CIRCUIT_EVENT_COLUMNS))
        elif not self.with_storage:
            ev = ev.drop(columns=["storage_voltage"])
        ev["kind"] = ev["kind"].astype(int)
        ev["pass_index"] = ev["pass_index"].astype(int) + 1
        ev = ev.rename(columns={"pass_index": "pass", "work": "beam_work",
                                "max_force": "max_contact_force"})
        ev.insert(1, "event", [EVENT_NAMES[k] for k in ev["kind"]])
        if self.modes is not None:
            _add_modes(ev, self.events[:, EV_X], self.events[:, EV_V],
                       self.modal_columns(self.events, N_EVENT_COLS), self.modes)
        return ev


def _add_modes(table: pd.DataFrame, x, v, extra, modes) -> None:
    """Columns q1, dq1, ..., qN, dqN (every mode's coordinate and rate [W, W/T]) and
    clamp_curvature (sum c_i q_i, in mode 1's units per tip deflection [W])."""
    from ..modes import clamp_curvature, modal_coordinates

    q, dq = modal_coordinates(x, v, extra, modes)
    for i in range(len(q)):
        table[f"q{i + 1}"] = q[i]
        table[f"dq{i + 1}"] = dq[i]
    table["clamp_curvature"] = clamp_curvature(x, v, extra, modes)


def series_table(params: Parameters, t, samples, with_circuit: bool = False,
                 with_storage: bool = False) -> pd.DataFrame:
    """The sample table of a run: its sample array with the plectrum and named columns.

    Parameters
    ----------
    params : Parameters
        The model [ND]; gives u(t) and, for the resistor, the load power.
    t : numpy.ndarray
        Sample times [T].
    samples : numpy.ndarray
        One row per sample time, columns ``columns.SAMPLE_COLUMNS`` [ND].
    with_circuit : bool, default False
        A circuit other than the resistor [ND]: no ``power`` column, ``circuit_loss`` instead.
    with_storage : bool, default False
        With ``with_circuit``, keep the ``storage_voltage`` column [ND].

    Returns
    -------
    pandas.DataFrame
        One row per sample [ND]: t [T], x [W], v [W/T], y [V], u [W], force [W], power [E/T]
        (resistor only), cumulative impulse [W/T] and harvested_energy [E]; with a circuit
        circuit_loss [E] (and storage_voltage [V]).
    """
    cols = dict(zip(SAMPLE_COLUMNS, samples.T, strict=True))
    if with_circuit:
        table = {"t": t, "x": cols["x"], "v": cols["v"], "y": cols["y"],
                 "u": plectrum_displacement(t, params), "force": cols["force"],
                 "impulse": cols["impulse"], "harvested_energy": cols["harvested_energy"]}
        table.update({name: cols[name] for name in CIRCUIT_SAMPLE_COLUMNS
                      if with_storage or name != "storage_voltage"})
        return pd.DataFrame(table)
    return pd.DataFrame({
        "t": t,
        "x": cols["x"],
        "v": cols["v"],
        "y": cols["y"],
        "u": plectrum_displacement(t, params),
        "force": cols["force"],
        "power": load_power(cols["y"], params.rho, params.theta_e),
        "impulse": cols["impulse"],
        "harvested_energy": cols["harvested_energy"],
    })
