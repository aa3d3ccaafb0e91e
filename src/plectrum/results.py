"""Result objects of the drivers and the tables built from a run's kernel output.

:class:`plectrum.kernels.trajectory.Trajectory` holds what one run returned (sample and event
arrays); :class:`SinglePluck` and :class:`PeriodicPluck` add the summaries the CLI and the
workflow report, in the vocabulary of :mod:`plectrum.vocabulary`. pandas tables are built on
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
from .kernels.contact import CONTACT_GEOMETRIC, CONTACT_LOSS, CONTACT_START, EVENT_NAMES
from .kernels.passes import release_spring_energy
from .kernels.trajectory import Trajectory, series_table
from .parameters import Parameters

__all__ = ["EPISODE_COLUMNS", "PeriodicPluck", "SinglePluck", "Trajectory", "contact_episodes",
           "series_table"]


EPISODE_COLUMNS = ("pass", "contact_start", "separation_time", "contact_end", "impulse",
                   "max_contact_force", "beam_work", "plectrum_work", "release_x", "release_v",
                   "release_y")


def contact_episodes(events: np.ndarray, params: Parameters) -> dict:
    """Contact episodes from an event log, as a dict of numpy columns (EPISODE_COLUMNS; the
    vocabulary of docs/architecture.md): the pass (from 1), start and end times, how the
    contact ended, its impulse, peak force, the work on the beam and by the plectrum
    (:mod:`plectrum.kernels.passes`) and the state at release."""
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


@dataclass
class SinglePluck:
    """A single pluck from rest; tau = 0 at first contact (u = 0, rising)."""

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
        return self.trajectory.series

    @cached_property
    def episodes(self) -> pd.DataFrame:
        return pd.DataFrame(self.episode_columns, columns=list(EPISODE_COLUMNS))

    @property
    def contact_start(self) -> float:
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
        }


@dataclass
class PeriodicPluck:
    """Periodic plucking from rest: series, the per-pass table (``passes``, one row per pass,
    numbered from 1; columns in docs/architecture.md, "Vocabulary") and contact episodes."""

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
        return self.trajectory.series

    @property
    def plucked_passes(self) -> list[int]:
        """The passes (from 1) in which the plectrum plucked."""
        return [int(r) for r in self.passes.loc[self.passes["plucked"], "pass"]]

    @property
    def revolutions(self) -> pd.DataFrame:
        """Deprecated name of :attr:`passes` (kept for one release)."""
        warnings.warn("PeriodicPluck.revolutions is now PeriodicPluck.passes",
                      DeprecationWarning, stacklevel=2)
        return self.passes

    @property
    def plucked_revolutions(self) -> list[int]:
        """Deprecated name of :attr:`plucked_passes` (kept for one release)."""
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
        }
