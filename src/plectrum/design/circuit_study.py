"""Which interface circuit to build: the studies behind ``snakemake circuits``.

Every number is a simulation of `plectrum.circuits` through the drivers (single plucks,
periodic runs from rest, the batch kernel's cells); nothing here restates a circuit's law.

* `compare`: one pluck from rest and ``revolutions`` periodic passes per circuit: the
  harvested energy, the circuit's losses and the mean power, beside the resistor's;
* `voltage_sweep`, `pluck_voltage_sweep` and `best_voltage`: the bridge's
  (or SSHI's) mean power of periodic runs, or energy of one pluck, against its sink voltage
  y_b, and the best y_b per plucking speed;
* `gain_map`: SECE and SSHI over the bridge at their best y_b, across v_p and w_d;
* `charging`: a harvester file or table charging a capacitor from 0 V, in SI.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
import pandas as pd

from ..circuits import SECE, SSHI, Battery, Circuit, Resistor, Storage, from_si
from ..parameters import ParameterError, Parameters
from ..simulate import periodic_pluck, single_pluck
from .maps import grid_cells, simulate_cells

__all__ = ["COMPARE_COLUMNS", "best_voltage", "charging", "compare", "comparison_circuits",
           "gain_map", "pluck_voltage_sweep", "voltage_sweep"]

COMPARE_COLUMNS = ("label", "circuit", "parameters", "single_pluck_energy", "single_pluck_loss",
                   "harvested_energy", "circuit_loss", "mean_power", "t_end", "passes",
                   "n_plucked", "relative_to_resistor")


def compare(base: Parameters, circuits: Mapping[str, Circuit], *, t_single: float = 500.0,
            revolutions: int = 30, zone: str = "rising", method: str = "taylor",
            rtol: float = 1e-10, atol: float = 1e-12) -> pd.DataFrame:
    """The circuits side by side: one pluck from rest and a periodic run each.

    Parameters
    ----------
    base : Parameters
        The model at the compared speed [ND].
    circuits : Mapping
        Label -> `plectrum.circuits.Circuit` [ND], the resistor among them.
    t_single : float, default 500
        End of the single pluck [T].
    revolutions : int, default 30
        Zone passes of the periodic run [ND].
    zone : {"rising", "symmetric"}
        The contact zone [ND].
    method : {"taylor", "rk", "exact"}
        The solver [ND].
    rtol, atol : float
        Tolerances of rk and taylor [ND] (relative) and [W, W/T, V] (absolute).

    Returns
    -------
    pandas.DataFrame
        One row per circuit [ND]: label, circuit, parameters, single_pluck_energy [E] and
        single_pluck_loss [E] over [0, t_single], the periodic run's harvested_energy [E],
        circuit_loss [E], mean_power [E/T] (harvested energy / t_end), t_end [T], passes and
        n_plucked [ND], relative_to_resistor [ND] (mean power over the resistor row's).
    """
    rows = []
    tol = {"rtol": rtol, "atol": atol}
    for label, circuit in circuits.items():
        one = single_pluck(base, t_end=t_single, n_samples=2, method=method, circuit=circuit,
                           **tol)
        run = periodic_pluck(base, revolutions=revolutions, zone=zone, method=method,
                             circuit=circuit, dt_sample=1e300, **tol)
        fields = {k: v for k, v in circuit.as_dict().items() if k != "circuit"}
        rows.append({"label": label, "circuit": circuit.name,
                     "parameters": ", ".join(f"{k}={v:.6g}" for k, v in fields.items()),
                     "single_pluck_energy": one.harvested_energy,
                     "single_pluck_loss": one.circuit_loss,
                     "harvested_energy": run.harvested_energy, "circuit_loss": run.circuit_loss,
                     "mean_power": run.harvested_energy / run.stats["t_end"],
                     "t_end": run.stats["t_end"], "passes": len(run.passes),
                     "n_plucked": len(run.plucked_passes)})
    df = pd.DataFrame(rows)
    resistor = df.index[df["circuit"] == "resistor"]
    ref = df.loc[resistor[0], "mean_power"] if len(resistor) else math.nan
    df["relative_to_resistor"] = df["mean_power"] / ref
    return df[list(COMPARE_COLUMNS)]


def comparison_circuits(sweep: pd.DataFrame, base: Parameters, *, storage: Mapping,
                        sece: Mapping, inversion: float, diode_drop: float = 0.0
                        ) -> dict[str, Circuit]:
    """The circuits `compare` sets side by side.

    The bridge and SSHI each sit at the sink voltage best for one pluck from rest in
    ``sweep`` (their periodic mean power against y_b jumps with the pluck pattern, so its
    maximum is a spike, not a design).

    Parameters
    ----------
    sweep : pandas.DataFrame
        A `pluck_voltage_sweep` at base's speed with a ``circuit`` column battery/sshi
        [ND].
    base : Parameters
        The model [ND] (the resistor is ``base.rho``).
    storage : Mapping
        The storage capacitor's capacitance_ratio and load [ND].
    sece : Mapping
        SECE's efficiency [ND].
    inversion : float
        SSHI's q [ND].
    diode_drop : float, default 0
        The bridges' drop y_d [V].

    Returns
    -------
    dict
        Label -> `plectrum.circuits.Circuit` [ND]: resistor, bridge, storage, sece,
        sshi.
    """
    best = {k: float(best_voltage(g, quantity="single_pluck_energy")["voltage_opt"].iloc[0])
            for k, g in sweep.groupby("circuit")}
    return {"resistor": Resistor(base.rho),
            "bridge (battery)": Battery(best["battery"], diode_drop),
            "storage capacitor": Storage(diode_drop=diode_drop, **storage),
            "SECE": SECE(**sece),
            "SSHI": SSHI(inversion, best["sshi"], diode_drop)}


def _circuit(kind: str, voltage: float, diode_drop: float, inversion: float) -> Circuit:
    if kind == "battery":
        return Battery(voltage, diode_drop)
    if kind == "sshi":
        return SSHI(inversion, voltage, diode_drop)
    raise ParameterError("kind", kind, "must be 'battery' or 'sshi'")


def voltage_sweep(base: Parameters, cells: Mapping, voltages, revolutions: int = 30,
                  zone: str = "rising", *, kind: str = "battery", diode_drop: float = 0.0,
                  inversion: float = 0.0, **kw) -> pd.DataFrame:
    """Periodic runs from rest for every cell and sink voltage, in the batch kernel.

    Parameters
    ----------
    base : Parameters
        The model [ND].
    cells : Mapping
        Parameters fields -> arrays, as `plectrum.design.simulate_cells`, in the fields'
        units [1/T, W, ND].
    voltages : array_like
        Sink voltages y_b [V].
    revolutions : int, default 30
        Zone passes per run [ND].
    zone : {"rising", "symmetric"}
        The contact zone [ND].
    kind : {"battery", "sshi"}
        The circuit [ND].
    diode_drop : float, default 0
        The bridge's drop y_d [V].
    inversion : float, default 0
        SSHI's q [ND].
    **kw
        Options of the batch (rtol, atol) [ND].

    Returns
    -------
    pandas.DataFrame
        One row per (cell, voltage) [ND]: the cells' columns, voltage [V], mean_power [E/T],
        harvested_energy [E], n_plucked [ND], t_end [T].
    """
    voltages = np.atleast_1d(np.asarray(voltages, dtype=np.float64))
    parts = []
    for v in voltages:
        sim = simulate_cells(base, cells, revolutions, zone, displacement=False,
                             circuit=_circuit(kind, float(v), diode_drop, inversion), **kw)
        n = sim["t_end"].size
        part = {k: np.broadcast_to(np.asarray(a, dtype=np.float64), (n,)) for k, a in
                cells.items()}
        part.update({"voltage": np.full(n, v), "harvested_energy": sim["harvested_energy"],
                     "mean_power": sim["harvested_energy"] / sim["t_end"],
                     "n_plucked": sim["plucked"].sum(axis=1), "t_end": sim["t_end"]})
        parts.append(pd.DataFrame(part))
    return pd.concat(parts, ignore_index=True)


def pluck_voltage_sweep(base: Parameters, speeds, voltages, *, kind: str = "battery",
                        diode_drop: float = 0.0, inversion: float = 0.0, t_end: float = 500.0,
                        method: str = "taylor", rtol: float = 1e-10,
                        atol: float = 1e-12) -> pd.DataFrame:
    """One pluck from rest into the bridge (or SSHI) for every speed and sink voltage.

    Parameters
    ----------
    base : Parameters
        The model [ND]; speeds change omega at its R.
    speeds : array_like
        Plucking speeds v_p [W/T].
    voltages : array_like
        Sink voltages y_b [V].
    kind : {"battery", "sshi"}
        The circuit [ND].
    diode_drop : float, default 0
        The bridge's drop y_d [V].
    inversion : float, default 0
        SSHI's q [ND].
    t_end : float, default 500
        End of each pluck [T].
    method : {"taylor", "rk", "exact"}
        The solver [ND].
    rtol, atol : float
        Tolerances of rk and taylor [ND] (relative) and [W, W/T, V] (absolute).

    Returns
    -------
    pandas.DataFrame
        One row per (speed, voltage) [ND]: speed [W/T], omega [1/T], voltage [V],
        single_pluck_energy [E], single_pluck_loss [E].
    """
    rows = []
    for v_p in np.atleast_1d(np.asarray(speeds, dtype=np.float64)):
        for v in np.atleast_1d(np.asarray(voltages, dtype=np.float64)):
            r = single_pluck(base, float(v_p), t_end=t_end, n_samples=2, method=method,
                             circuit=_circuit(kind, float(v), diode_drop, inversion),
                             rtol=rtol, atol=atol)
            rows.append({"speed": float(v_p), "omega": float(v_p) / base.R, "voltage": float(v),
                         "single_pluck_energy": r.harvested_energy,
                         "single_pluck_loss": r.circuit_loss})
    return pd.DataFrame(rows)


def best_voltage(sweep: pd.DataFrame, by=("omega",), quantity: str = "mean_power"
                 ) -> pd.DataFrame:
    """The best sink voltage of each cell of a voltage sweep.

    Parameters
    ----------
    sweep : pandas.DataFrame
        A `voltage_sweep` or `pluck_voltage_sweep` table [ND].
    by : sequence of str, default ("omega",)
        The columns that make a cell [ND].
    quantity : str, default "mean_power"
        What to maximise [ND] (``single_pluck_energy`` for a pluck sweep).

    Returns
    -------
    pandas.DataFrame
        One row per cell [ND]: the ``by`` columns, voltage_opt [V], the quantity at it [E/T or
        E], at_grid_edge [ND] (the best is an end of the voltage grid: the optimum may lie
        beyond).
    """
    by = list(by)
    idx = sweep.groupby(by, sort=False)[quantity].idxmax()
    best = sweep.loc[idx.to_numpy(), [*by, "voltage", quantity]].reset_index(drop=True)
    lo, hi = sweep["voltage"].min(), sweep["voltage"].max()
    best["at_grid_edge"] = (best["voltage"] == lo) | (best["voltage"] == hi)
    return best.rename(columns={"voltage": "voltage_opt"})


def gain_map(base: Parameters, omega, w_d, voltages, revolutions: int = 30,
             zone: str = "rising", *, diode_drop: float = 0.0, inversion: float = 0.8,
             sece, **kw) -> pd.DataFrame:
    """SECE and SSHI against the bridge over omega × w_d (omega outer).

    Parameters
    ----------
    base : Parameters
        The model [ND].
    omega : array_like
        Rotation rates [1/T].
    w_d : array_like
        Overlaps [W].
    voltages : array_like
        Sink voltages y_b searched for the bridge and SSHI [V].
    revolutions : int, default 30
        Zone passes per run [ND].
    zone : {"rising", "symmetric"}
        The contact zone [ND].
    diode_drop : float, default 0
        The bridges' drop y_d [V].
    inversion : float, default 0.8
        SSHI's q [ND].
    sece : plectrum.circuits.SECE
        The SECE circuit [ND].
    **kw
        Options of the batch (rtol, atol) [ND].

    Returns
    -------
    pandas.DataFrame
        One row per cell [ND]: omega [1/T], w_d [W], the mean power [E/T] of the resistor,
        of the bridge and of SSHI each at its best y_b [V] (``*_at_edge``: the best is an end
        of the grid), of SECE, and the gains sece_gain, sshi_gain over the bridge's best [ND].
    """
    om, wd = grid_cells(omega, w_d)
    cells = {"omega": om, "w_d": wd}
    by = ["omega", "w_d"]
    bridge = best_voltage(voltage_sweep(base, cells, voltages, revolutions, zone,
                                        diode_drop=diode_drop, **kw), by)
    sshi = best_voltage(voltage_sweep(base, cells, voltages, revolutions, zone, kind="sshi",
                                      diode_drop=diode_drop, inversion=inversion, **kw), by)
    s = simulate_cells(base, cells, revolutions, zone, displacement=False, circuit=sece, **kw)
    r = simulate_cells(base, cells, revolutions, zone, displacement=False, **kw)
    out = pd.DataFrame({"omega": om, "w_d": wd, "speed": om * base.R,
                        "resistor_power": r["harvested_energy"] / r["t_end"],
                        "bridge_power": bridge["mean_power"].to_numpy(),
                        "bridge_voltage": bridge["voltage_opt"].to_numpy(),
                        "sshi_power": sshi["mean_power"].to_numpy(),
                        "sshi_voltage": sshi["voltage_opt"].to_numpy(),
                        "sece_power": s["harvested_energy"] / s["t_end"],
                        "bridge_at_edge": bridge["at_grid_edge"].to_numpy(),
                        "sshi_at_edge": sshi["at_grid_edge"].to_numpy()})
    with np.errstate(divide="ignore", invalid="ignore"):
        out["sece_gain"] = out["sece_power"] / out["bridge_power"]
        out["sshi_gain"] = out["sshi_power"] / out["bridge_power"]
    return out


def charging(harvester, base: Parameters, capacitance_f: float, target_v: float,
             passes: int, *, diode_drop_v: float = 0.0, dt_sample: float = 0.05,
             zone: str = "rising", method: str = "taylor", rtol: float = 1e-10,
             atol: float = 1e-12) -> tuple[pd.DataFrame, dict]:
    """A harvester charging a capacitor from 0 V through a diode bridge, in SI.

    Parameters
    ----------
    harvester : str or Harvester
        Table "1" or "A1", or a harvester file [ND] (`plectrum.physical.si_model`).
    base : Parameters
        The plectrum (its omega [1/T], R [W], w_d [W]) [ND].
    capacitance_f : float
        The capacitor [F].
    target_v : float
        The voltage to reach [V].
    passes : int
        Zone passes [ND].
    diode_drop_v : float, default 0
        The bridge's drop [V].
    dt_sample : float, default 0.05
        Sample step of the series [T].
    zone : {"rising", "symmetric"}
        The contact zone [ND].
    method : {"taylor", "rk", "exact"}
        The solver [ND].
    rtol, atol : float
        Tolerances of rk and taylor [ND] (relative) and [W, W/T, V] (absolute).

    Returns
    -------
    tuple of (pandas.DataFrame, dict)
        The series in SI (t_s [s], storage_voltage_v [V], stored_energy_uj [µJ]: the
        capacitor's energy, piezo_voltage_v [V]) and a summary: time_to_target_s [s] (linear
        between samples; NaN if never reached), final_voltage_v [V], t_end_s [s],
        pass_period_s [s], rpm [rpm], capacitance_ratio [ND], plucked_passes [ND] and
        voltage_scale_v [V].
    """
    from ..physical import circuit_scales, si_model

    params, scales = si_model(harvester, base)
    sc = circuit_scales(scales)
    circuit = from_si("storage", sc, capacitance_ratio=capacitance_f, load=math.inf,
                      diode_drop=diode_drop_v)
    run = periodic_pluck(params, revolutions=passes, zone=zone, method=method,
                         circuit=circuit, dt_sample=dt_sample, rtol=rtol, atol=atol)
    s = run.series
    volts = s["storage_voltage"].to_numpy() * scales.V
    t_s = s["t"].to_numpy() * scales.T
    energy_uj = 0.5 * capacitance_f * volts**2 * 1e6
    series = pd.DataFrame({"t_s": t_s, "storage_voltage_v": volts, "stored_energy_uj": energy_uj,
                           "piezo_voltage_v": s["y"].to_numpy() * scales.V})
    above = np.flatnonzero(volts >= target_v)
    t_hit = math.nan
    if above.size:
        i = int(above[0])
        t_hit = float(t_s[0]) if i == 0 else float(np.interp(
            target_v, volts[i - 1:i + 1], t_s[i - 1:i + 1]))
    summary = {"harvester": str(harvester), "capacitance_f": capacitance_f,
               "capacitance_ratio": circuit.capacitance_ratio, "target_v": target_v,
               "time_to_target_s": t_hit, "passes": passes,
               "pass_period_s": params.pass_period * scales.T,
               "final_voltage_v": float(volts[-1]), "t_end_s": float(t_s[-1]),
               "voltage_scale_v": scales.V, "plucked_passes": len(run.plucked_passes),
               "rpm": params.omega / scales.T * 60.0 / (2.0 * math.pi)}
    return series, summary
