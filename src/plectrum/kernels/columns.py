"""Column layout of the kernels' output arrays: one home for every index.

The numba kernels write plain float arrays; these constants name their columns, and the table
builders turn them into pandas columns of the same names. ``harvested_energy`` is always the
load energy Q = int (rho/theta_e) y^2 dt (docs/architecture.md, "Power and energy"), never
the stored E.
"""

from __future__ import annotations

from numba import njit

__all__ = [
    "CIRCUIT_EVENT_COLUMNS", "CIRCUIT_SAMPLE_COLUMNS", "EV_LOSS", "EV_STORAGE", "S_LOSS",
    "S_STORAGE", "EVENT_COLUMNS", "N_EVENT_COLS", "log_event", "N_SAMPLE_COLS", "SAMPLE_COLUMNS",
    "EV_KIND", "EV_T", "EV_PASS", "EV_X", "EV_V", "EV_Y", "EV_IMPULSE", "EV_WORK",
    "EV_DISSIPATED", "EV_HARVESTED", "EV_MAX_FORCE", "N_STATE_COLS",
    "S_X", "S_V", "S_Y", "S_FORCE", "S_IMPULSE", "S_HARVESTED",
]

# Output samples: one row per requested sample time.
# The last two are NaN for the resistor: the circuit's losses (any other circuit) and its
# storage capacitor's voltage y_s (the storage circuit only).
SAMPLE_COLUMNS = ("x", "v", "y", "force", "impulse", "harvested_energy", "circuit_loss",
                  "storage_voltage")
(S_X, S_V, S_Y, S_FORCE, S_IMPULSE, S_HARVESTED, S_LOSS,
 S_STORAGE) = range(len(SAMPLE_COLUMNS))
CIRCUIT_SAMPLE_COLUMNS = SAMPLE_COLUMNS[S_LOSS:]
N_SAMPLE_COLS = len(SAMPLE_COLUMNS)

# Event log: one row per zone entry/exit, contact start/end and circuit event, with the state
# and the running quadratures at that instant (max_force: the peak force of the episode that
# ends). With a circuit other than the resistor the event loop also fills circuit_loss (and,
# for storage, storage_voltage); harvested_energy includes the energies it books in closed form.
EVENT_COLUMNS = ("kind", "t", "pass_index", "x", "v", "y", "impulse", "work", "dissipated",
                 "harvested_energy", "max_force", "circuit_loss", "storage_voltage")
(EV_KIND, EV_T, EV_PASS, EV_X, EV_V, EV_Y, EV_IMPULSE, EV_WORK, EV_DISSIPATED, EV_HARVESTED,
 EV_MAX_FORCE, EV_LOSS, EV_STORAGE) = range(len(EVENT_COLUMNS))
CIRCUIT_EVENT_COLUMNS = EVENT_COLUMNS[EV_LOSS:]
N_EVENT_COLS = len(EVENT_COLUMNS)


# The state's first seven entries, in the columns from EV_X; with the beam's higher modes
# (plectrum.modes) their (q_i, q_i') follow the last column, in both tables.
N_STATE_COLS = EV_HARVESTED - EV_X + 1


@njit(cache=True)
def log_event(events, n_events, kind, t, pass_index, s, max_force):
    """Write one event row (the state s and its quadratures at t); returns the new count.
    Counts past the log's capacity, so a caller can retry with more room."""
    if n_events < events.shape[0]:
        events[n_events, EV_KIND] = kind
        events[n_events, EV_T] = t
        events[n_events, EV_PASS] = pass_index
        for j in range(N_STATE_COLS):
            events[n_events, EV_X + j] = s[j]
        for j in range(N_STATE_COLS, s.shape[0]):
            events[n_events, N_EVENT_COLS + j - N_STATE_COLS] = s[j]
        events[n_events, EV_MAX_FORCE] = max_force
    return n_events + 1
