"""Your own harvester: a device file (beam, rotor, load, limits in SI) and its design map.

A device file (read by `plectrum.physical.load_device`, re-exported here) is a
harvester file (`plectrum.physical.load_harvester`: layers, lengths,
widths, thicknesses, moduli, densities, d31 or e31, eps33, damping) with three optional
sections that complete the device (``config/harvesters/*.yaml`` are examples):

* ``rotor``: ``radius_mm``, the contact stiffness as ``kappa`` (over the beam's modal
  stiffness) or ``contact_stiffness_n_m``, ``plectra`` (N evenly spaced, default 1) and the
  speed range ``rpm: [min, max]``;
* ``load_kohm``: the load resistance (null: the load that gives the paper's rho = 4.78);
* ``limits``: ``max_contact_force_n``, ``max_tip_displacement_mm``, ``max_strain`` (peak
  surface strain of the piezoelectric layers at the clamp, from the mode shape's curvature
  times the tip displacement, `plectrum.physical.clamp_strain_per_tip`); null: none.

`si_design_map` runs the pluck map over rotation speed [rpm] x overlap [mm] for a device
and reports it in SI: mean power (mW), energy per pluck (uJ), power density (mW/cm^3 of the
beam's volume), peak contact force (N), tip displacement (mm), peak strain, and whether the
limits hold (at every speed of the band when a speed band is given). The beam is linear
(gamma = 0), so the results do not depend on the length scale W that makes them dimensionless.
"""

from __future__ import annotations

import math
from dataclasses import asdict

import numpy as np
import pandas as pd

from ..parameters import ParameterError, baseline
from ..physical import (
    DEFAULT_LENGTH_SCALE,
    Device,
    Limits,
    Rotor,
    clamp_strain_per_tip,
    dimensionless,
    load_device,
    load_for_rho,
    modal_model,
)
from .maps import DEFAULT_BAND_POINTS, evaluate_cells, grid_cells

# Device, Limits, Rotor and load_device live in plectrum.physical with the rest of the file
# schema (light to import: the workflow checks a device file while it parses the Snakefile);
# they are re-exported here, beside what runs a device
__all__ = ["DESIGN_INPUTS", "DesignInputError", "Device", "Limits", "Rotor", "SI_COLUMNS",
           "design_input", "device_model", "device_summary_si", "load_device",
           "si_design_map"]

# The design input behind each field of the dimensionless model, as the user gives it (an
# argument of `si_design_map`, the CLI's option of the same name, or the device file's key),
# so that a refusal names what the user gave and in its unit, not the field behind it.
DESIGN_INPUTS = {"omega": "rpm", "w_d": "overlap_mm", "rho": "load_kohm",
                 "n_plectra": "plectra", "revolutions": "revolutions",
                 "kappa": "rotor.kappa", "R": "rotor.radius_mm", "eta": "damping_ratio",
                 "theta_e": "piezo"}


class DesignInputError(ParameterError):
    """A design input refused (`si_design_map`, `device_model`): ``name`` the input as the
    user gave it (a key of `DESIGN_INPUTS`' values), ``value`` in its unit, ``field`` the
    model's field behind it."""

    def __init__(self, name: str, value, reason: str, field: str):
        self.field = field
        super().__init__(name, value, reason)


def design_input(exc: ParameterError, scales=None, length_scale=DEFAULT_LENGTH_SCALE):
    """A refusal of the dimensionless model as the design input it comes from.

    Parameters
    ----------
    exc : ParameterError
        The refusal, naming a field of `plectrum.Parameters` [ND].
    scales : plectrum.physical.Scales, optional
        The device's scales [s, m, V, Ω] (to give rpm and the load in their units).
    length_scale : float, default 1e-4
        The length scale W [m].

    Returns
    -------
    ParameterError
        A `DesignInputError` naming the input (`DESIGN_INPUTS`) with its value in that
        input's unit [rpm, mm, kΩ, ND]; ``exc`` itself for a field no input sets.
    """
    name = DESIGN_INPUTS.get(exc.name)
    if name is None or isinstance(exc, DesignInputError):
        return exc
    value = exc.value
    if isinstance(value, float) and exc.name == "w_d":
        value = value * length_scale * 1e3  # mm
    elif isinstance(value, float) and exc.name == "omega" and scales is not None:
        value = value * 60.0 / (2.0 * math.pi * scales.T)  # rpm
    elif exc.name == "rho" and scales is not None:
        value = scales.load_ohm * 1e-3  # kOhm
    shown = "" if name in ("plectra", "revolutions") else \
        f" (the model's {exc.name} = {exc.value!r})"
    return DesignInputError(name, value, f"{exc.reason}{shown}", exc.name)

SI_COLUMNS = ("rpm", "overlap_mm", "load_kohm", "plectra", "mean_power_mw",
              "energy_per_pluck_uj", "power_density_mw_cm3", "max_contact_force_n",
              "max_tip_displacement_mm", "peak_strain", "feasible")


def device_model(device: Device, rpm: float, overlap_mm: float, load_kohm=None, plectra=None,
                 length_scale: float = DEFAULT_LENGTH_SCALE):
    """The dimensionless model of a device file at one operating point.

    Parameters
    ----------
    device : Device
        The device file's contents [ND] (`load_device`).
    rpm : float
        Rotor speed [rpm].
    overlap_mm : float
        Overlap of plectrum and beam tip [mm].
    load_kohm : float, optional
        Load resistance [kΩ]; default the file's (or the baseline's rho).
    plectra : int, optional
        Plectra on the rotor [ND]; default the file's.
    length_scale : float, default 1e-4
        The length scale W [m].

    Returns
    -------
    tuple of (Parameters, Scales)
        The model [ND] and its SI scales [s, m, V, Ω] (`plectrum.physical.Scales`).

    Raises
    ------
    DesignInputError
        An input the model refuses, named as given (rpm, overlap_mm, load_kohm, plectra) or
        as the device file's key.
    """
    try:
        return _device_model(device, rpm, overlap_mm, load_kohm, plectra, length_scale)
    except ParameterError as exc:
        raise design_input(exc, None, length_scale) from None


def _device_model(device, rpm, overlap_mm, load_kohm, plectra, length_scale):
    h = device.harvester
    load = load_kohm if load_kohm is not None else device.load_kohm
    load_ohm = load * 1e3 if load is not None else load_for_rho(h, baseline().rho)
    omega_n = modal_model(h).omega_n
    n = int(plectra if plectra is not None else device.rotor.plectra)
    W = float(length_scale)
    p, sc = dimensionless(h, load_ohm, h.damping_ratio, W, device.kappa(),
                          device.rotor.radius_mm * 1e-3 / W, rpm * 2 * math.pi / 60 / omega_n,
                          overlap_mm * 1e-3 / W)
    return p.replace(n_plectra=n), sc


def si_design_map(device: Device, rpm, overlap_mm, load_kohm=None, plectra=None,
                  revolutions: int = 30, zone: str = "rising", *, speed_band: float = 0.0,
                  band_points: int = DEFAULT_BAND_POINTS, check: bool = False,
                  length_scale: float = DEFAULT_LENGTH_SCALE, progress=False,
                  **kw) -> pd.DataFrame:
    """The pluck map of a device over rpm × overlap, in SI.

    Parameters
    ----------
    device : Device
        The device file's contents [ND] (`load_device`).
    rpm : array_like
        Rotor speeds [rpm] (the outer axis).
    overlap_mm : array_like
        Overlaps [mm] (the inner axis).
    load_kohm : float, optional
        Load resistance [kΩ]; default the file's.
    plectra : int, optional
        Plectra on the rotor [ND]; default the file's.
    revolutions : int, default 30
        Zone passes per cell [ND].
    zone : {"rising", "symmetric"}
        The contact zone [ND].
    speed_band : float, default 0
        Relative speed drift b [ND]: with b > 0 each cell is also run at rpm (1 + s),
        s in linspace(-b, b, band_points), and ``feasible`` must hold at every band point.
    band_points : int, default 9
        Points of the speed band [ND].
    check : bool, default False
        Recompute every cell independently (the ``converged`` column) [ND].
    length_scale : float, default 1e-4
        The length scale W [m].
    progress : bool, default False
        A progress bar on stderr [ND].
    **kw
        Options of `plectrum.design.maps.evaluate_cells` (method, dt_sample, modes, ...)
        [ND]. ``modes`` (`plectrum.physical.dimensionless_modes`): the clamp strain is every
        mode's (the cells' ``max_clamp_curvature``), not the tip's times mode 1's shape.

    Returns
    -------
    pandas.DataFrame
        One row per cell [ND], rpm outer: SI_COLUMNS first (rpm [rpm], overlap [mm], mean power
        [mW], power density [mW/cm³] per beam volume, contact force [N], tip displacement [mm],
        clamp strain, ``feasible``: every stated limit holds), then the dimensionless map columns
        of `plectrum.design.maps.evaluate_cells`.

    Raises
    ------
    DesignInputError
        Before any cell runs: an input the model refuses, or a cell that `plectrum.periodic_pluck`
        would refuse (its span, its stiffness x time, the revolutions), named as the user gave
        it (rpm, overlap_mm, load_kohm, plectra, revolutions, or the device file's key) with its
        value in that input's unit.
    ParameterError
        A bad option of `plectrum.design.maps.evaluate_cells` (method, speed band, ...).
    """
    rpm = np.atleast_1d(np.asarray(rpm, dtype=np.float64))
    overlap_mm = np.atleast_1d(np.asarray(overlap_mm, dtype=np.float64))
    base, sc = device_model(device, float(rpm[0]), float(overlap_mm[0]), load_kohm, plectra,
                            length_scale)
    r, o = grid_cells(rpm, overlap_mm)
    omega = r * 2 * math.pi / 60 * sc.T
    cells = {"omega": omega, "w_d": o * 1e-3 / length_scale}
    try:  # every cell is checked (as periodic_pluck checks a run) before the first one runs
        df = evaluate_cells(base, cells, revolutions, zone, speed_band=speed_band,
                            band_points=band_points, check=check, progress=progress, **kw)
    except ParameterError as exc:
        raise design_input(exc, sc, length_scale) from None
    K = sc.modal.modal_stiffness_n_per_m
    strain = clamp_strain_per_tip(device.harvester)

    def joules(q):
        return sc.energy(np.asarray(q, dtype=float), base.rho, base.theta_e)

    si = pd.DataFrame({
        "rpm": r, "overlap_mm": o, "load_kohm": sc.load_ohm * 1e-3,
        "plectra": base.n_plectra,
        "mean_power_mw": joules(df["mean_power"]) / sc.T * 1e3,
        "energy_per_pluck_uj": joules(df["energy_per_pluck"]) * 1e6,
        "max_contact_force_n": df["max_contact_force"] * K * sc.W,
        "max_tip_displacement_mm": df["max_displacement"] * sc.W * 1e3,
    })
    si["power_density_mw_cm3"] = si["mean_power_mw"] / device.volume_cm3
    # the clamp curvature: every mode's with the beam's modes, else the tip's (mode 1's shape)
    curv = "max_clamp_curvature" if "max_clamp_curvature" in df else "max_displacement"
    si["peak_strain"] = df[curv] * sc.W * 1e3 * 1e-3 * strain  # (mm, as the tip's column)
    band = "band_" if speed_band else ""
    force = df[f"{band}max_contact_force"] * K * sc.W
    tip_mm = df[f"{band}max_displacement"] * sc.W * 1e3
    strain_band = (df[f"{band}{curv}"] * sc.W * 1e3).to_numpy() * 1e-3 * strain
    ok = np.ones(len(df), dtype=bool)
    lim = device.limits
    if lim.max_contact_force_n is not None:
        ok &= force.to_numpy() <= lim.max_contact_force_n
    if lim.max_tip_displacement_mm is not None:
        ok &= tip_mm.to_numpy() <= lim.max_tip_displacement_mm
    if lim.max_strain is not None:
        ok &= strain_band <= lim.max_strain
    si["feasible"] = ok
    if speed_band:
        si["band_mean_power_mw"] = joules(df["band_mean_power"]) / sc.T * 1e3
        si["band_min_power_mw"] = joules(df["band_min_power"]) / sc.T * 1e3
    return pd.concat([si, df], axis=1)


def device_summary_si(result, device: Device, scales, rpm: float, overlap_mm: float) -> dict:
    """What one pluck or periodic run of a device means for its design limits, in SI.

    Parameters
    ----------
    result : plectrum.results.SinglePluck or plectrum.results.PeriodicPluck
        The run [ND] (`device_model`'s model).
    device : Device
        The device file's contents [ND].
    scales : plectrum.physical.Scales
        Its SI scales [s, m, V, Ω].
    rpm : float
        Rotor speed [rpm].
    overlap_mm : float
        Overlap [mm].

    Returns
    -------
    dict
        ``harvester``, ``rpm`` [rpm], ``overlap_mm`` [mm], ``peak_voltage_v`` [V] and
        ``max_tip_displacement_mm`` [mm] (largest over the series' samples),
        ``max_clamp_strain`` [ND] (the run's largest clamp curvature, every mode's share,
        with the beam's modes; else that displacement; times
        `plectrum.physical.clamp_strain_per_tip`), ``max_contact_force_n`` [N] (the event
        log's exact peaks), ``limits`` (each limit of the file: its value, the run's and
        whether it holds) and ``within_limits`` (every stated limit holds) [ND].
    """
    series = result.series
    K = scales.modal.modal_stiffness_n_per_m
    if hasattr(result, "passes"):
        force = float(np.nanmax(result.passes["max_contact_force"], initial=0.0))
    else:
        force = float(result.max_contact_force)
    tip_mm = float(np.max(np.abs(series["x"]))) * scales.W * 1e3
    # the clamp's curvature: every mode's share, tracked by the event loop, with the beam's
    # modes (plectrum.modes); the sampled tip deflection's with the paper's one mode
    curv = result.trajectory.max_clamp_curvature
    if curv is None:
        curv = float(np.max(np.abs(series["x"])))
    strain = curv * scales.W * clamp_strain_per_tip(device.harvester)
    values = {"max_contact_force_n": force * K * scales.W, "max_tip_displacement_mm": tip_mm,
              "max_strain": strain}
    limits = {key: {"limit": limit, "value": values[key], "ok": bool(values[key] <= limit)}
              for key, limit in asdict(device.limits).items() if limit is not None}
    return {"harvester": device.harvester.name, "rpm": float(rpm),
            "overlap_mm": float(overlap_mm),
            "peak_voltage_v": float(np.max(np.abs(series["y"]))) * scales.V,
            "max_tip_displacement_mm": tip_mm, "max_clamp_strain": values["max_strain"],
            "max_contact_force_n": values["max_contact_force_n"], "limits": limits,
            "within_limits": all(v["ok"] for v in limits.values())}
