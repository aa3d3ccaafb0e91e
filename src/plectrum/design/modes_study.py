"""How many beam modes a device needs (issue "More than one mode"): one pluck of the device
with N modes (its series and a convergence table over N) and its design map with a few mode
counts, in SI. Tables only; the figures are `plectrum.presentation.modes_plots`, the report
section `plectrum.presentation.modes_report`.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..physical import clamp_strain_per_tip, dimensionless_modes, max_modes
from ..simulate import single_pluck
from .devices import Device, device_model, si_design_map

__all__ = ["MODE_CONVERGENCE_COLUMNS", "MODE_MAP_COLUMNS", "MODE_SERIES_COLUMNS",
           "mode_convergence", "mode_maps", "mode_pluck_series"]

MODE_SERIES_COLUMNS = ("modes", "t_ms", "tip_mm", "voltage_v", "clamp_strain")
MODE_CONVERGENCE_COLUMNS = ("modes", "energy_uj", "max_clamp_strain", "max_contact_force_n",
                       "separation_time_ms", "mode1_release_share")
MODE_MAP_COLUMNS = ("modes", "rpm", "overlap_mm", "mean_power_mw", "energy_per_pluck_uj",
               "max_contact_force_n", "max_tip_displacement_mm", "peak_strain", "feasible",
               "fragile")


def _pluck(device: Device, rpm: float, overlap_mm: float, n: int, t_end: float,
           n_samples: int, method: str):
    params, sc = device_model(device, rpm, overlap_mm)
    modes = dimensionless_modes(device.harvester, n)
    return single_pluck(params, t_end=t_end, n_samples=n_samples, method=method,
                        modes=modes), params, sc


def mode_pluck_series(device: Device, rpm: float, overlap_mm: float, n_modes,
                      window_ms: float = 8.0, n_samples: int = 4001,
                      method: str = "taylor") -> pd.DataFrame:
    """One pluck of the device from rest with each mode count: tip, voltage and clamp strain
    against time, in SI.

    Parameters
    ----------
    device : Device
        The device file's contents [ND].
    rpm : float
        Rotor speed [rpm].
    overlap_mm : float
        Overlap [mm].
    n_modes : sequence of int
        The mode counts N [ND] (each 1 … `plectrum.physical.max_modes`).
    window_ms : float, default 8
        The time each run covers [ms] (beyond the contact zone's exit).
    n_samples : int, default 4001
        Samples of each series [ND].
    method : {"taylor", "rk"}
        The solver [ND].

    Returns
    -------
    pandas.DataFrame
        MODE_SERIES_COLUMNS, one row per sample and mode count [ND]: modes, t_ms [ms], tip_mm
        [mm], voltage_v [V], clamp_strain (signed: sum c_i q_i times the strain per tip
        deflection) [ND].
    """
    strain = clamp_strain_per_tip(device.harvester)
    parts = []
    _, sc = device_model(device, rpm, overlap_mm)
    t_end = float(window_ms) * 1e-3 / sc.T
    for n in n_modes:
        r, params, sc = _pluck(device, rpm, overlap_mm, int(n), t_end, n_samples, method)
        s = r.series
        parts.append(pd.DataFrame({
            "modes": int(n), "t_ms": s["t"] * sc.T * 1e3, "tip_mm": s["x"] * sc.W * 1e3,
            "voltage_v": s["y"] * sc.V,
            "clamp_strain": s["clamp_curvature"] * sc.W * strain}))
    return pd.concat(parts, ignore_index=True)[list(MODE_SERIES_COLUMNS)]


def mode_convergence(device: Device, rpm: float, overlap_mm: float, t_end: float = 200.0,
                method: str = "taylor") -> pd.DataFrame:
    """One pluck with N = 1 … `plectrum.physical.max_modes` modes: what converges.

    Parameters
    ----------
    device : Device
        The device file's contents [ND].
    rpm : float
        Rotor speed [rpm].
    overlap_mm : float
        Overlap [mm].
    t_end : float, default 200
        End of each run [T].
    method : {"taylor", "rk"}
        The solver [ND].

    Returns
    -------
    pandas.DataFrame
        MODE_CONVERGENCE_COLUMNS, one row per N [ND]: energy_uj (harvested over the run) [µJ],
        max_clamp_strain (the run's peak, every mode's) [ND], max_contact_force_n [N],
        separation_time_ms [ms], mode1_release_share (mode 1's part of the modes' energy
        when the contact ended) [ND].
    """
    strain = clamp_strain_per_tip(device.harvester)
    rows = []
    for n in range(1, max_modes(device.harvester) + 1):
        r, params, sc = _pluck(device, rpm, overlap_mm, n, t_end, 3, method)
        summary = r.summary()
        energies = summary["mode_energies_at_release"]
        K = sc.modal.modal_stiffness_n_per_m
        rows.append({
            "modes": n,
            "energy_uj": sc.energy(r.harvested_energy, params.rho, params.theta_e) * 1e6,
            "max_clamp_strain": summary["max_clamp_curvature"] * sc.W * strain,
            "max_contact_force_n": r.max_contact_force * K * sc.W,
            "separation_time_ms": r.separation_time * sc.T * 1e3,
            "mode1_release_share": energies[0] / sum(energies) if sum(energies) > 0 else np.nan,
        })
    return pd.DataFrame(rows, columns=list(MODE_CONVERGENCE_COLUMNS))


def mode_maps(device: Device, rpm, overlap_mm, n_modes, revolutions: int = 20,
              progress=False, **kw) -> pd.DataFrame:
    """The device's design map (`plectrum.design.si_design_map`) with each mode count.

    Parameters
    ----------
    device : Device
        The device file's contents [ND].
    rpm, overlap_mm : array_like
        The grid's axes [rpm], [mm].
    n_modes : sequence of int
        The mode counts [ND].
    revolutions : int, default 20
        Zone passes per cell [ND].
    progress : bool, default False
        A progress bar [ND].
    **kw
        Further options of `si_design_map` [ND] (method, dt_sample, rtol, atol, ...).

    Returns
    -------
    pandas.DataFrame
        MODE_MAP_COLUMNS, one row per cell and mode count [ND] (the SI columns of
        `si_design_map`: mW, µJ, N, mm).
    """
    parts = []
    for n in n_modes:
        df = si_design_map(device, rpm, overlap_mm, revolutions=revolutions, progress=progress,
                           modes=dimensionless_modes(device.harvester, int(n)), **kw)
        parts.append(df.assign(modes=int(n))[list(MODE_MAP_COLUMNS)])
    return pd.concat(parts, ignore_index=True)
