"""The bridge the command line and the workflow use: a harvester at a load as the
dimensionless model with its scales, and results back in SI units.
"""

from __future__ import annotations

import math

from ..parameters import Parameters
from .beam import clamp_strain_per_tip, hermite_fe_frequency
from .files import harvester
from .scales import Scales, dimensionless, load_for_rho

__all__ = ["DEFAULT_LENGTH_SCALE", "circuit_scales", "circuit_summary_si", "parameter_report",
           "periodic_summary_si", "si_model", "single_summary_si"]


# --- the bridge used by the CLI and the workflow -----------------------------------------

# Not in the paper's tables: the damping ratio follows from the paper's eta (= 2 zeta), the
# load from its rho, and the length scale W is a choice (with gamma = 0 it only sets units:
# W = 0.1 mm makes the baseline overlap w_d = 3 a 0.3 mm overlap and R = 300 a 30 mm radius).
DEFAULT_LENGTH_SCALE = 1e-4


def si_model(table, base: Parameters, load_ohm: float | None = None,
             length_scale: float = DEFAULT_LENGTH_SCALE, factor_two: bool = False):
    """(Parameters, Scales) for a harvester (a table 1/A1, a Harvester or a harvester file)
    with the plectrum of ``base``.

    eta, kappa, R, omega, w_d, phi0, gamma and n_plectra come from ``base`` (dimensionless);
    rho and theta_e from the table and the load. ``load_ohm=None`` picks the load that gives
    base.rho.

    Parameters
    ----------
    table : str, os.PathLike or Harvester
        The harvester, as for `harvester` [ND].
    base : Parameters
        The plectrum, damping and nonlinearity [ND].
    load_ohm : float, optional
        The load resistance [Ω]; default the one that gives ``base.rho``.
    length_scale : float, default 1e-4
        The length scale W [m] (`DEFAULT_LENGTH_SCALE`, 0.1 mm).
    factor_two : bool, default False
        Double theta_e as eq. (5) prints it [ND].

    Returns
    -------
    params : Parameters
        The dimensionless model [ND].
    scales : Scales
        Its SI scales [ND]: T [s], W [m], V [V], the load [Ω] and the modal model.

    Raises
    ------
    ParameterError
        An unknown table, or a bad value (as for `dimensionless`).
    """
    h = harvester(table)
    load = load_for_rho(h, base.rho) if load_ohm is None else float(load_ohm)
    params, scales = dimensionless(h, load, base.eta / 2.0, length_scale, base.kappa, base.R,
                                   base.omega, base.w_d, base.phi0, factor_two=factor_two)
    return params.replace(gamma=base.gamma, n_plectra=base.n_plectra), scales


def circuit_scales(scales: Scales) -> dict:
    """The SI scales of an interface circuit (`plectrum.circuits.from_si`).

    Parameters
    ----------
    scales : Scales
        The harvester's scales at its load [s, m, V, Ω] (`dimensionless`).

    Returns
    -------
    dict
        ``voltage``: volts per unit y [V]; ``capacitance``: the piezo's C_p [F];
        ``omega_n``: the first natural frequency [rad/s].
    """
    return {"voltage": scales.V, "capacitance": scales.modal.capacitance_f,
            "omega_n": 1.0 / scales.T}


def circuit_summary_si(summary: dict, params: Parameters, scales: Scales) -> dict:
    """The circuit keys of a summary (`plectrum.results.CircuitResult.circuit_summary`)
    in SI.

    Parameters
    ----------
    summary : dict
        A result's ``summary()`` [ND].
    params : Parameters
        The model that ran [ND].
    scales : Scales
        Its SI scales [s, m, V, Ω].

    Returns
    -------
    dict
        Energies in uJ (the energy scale C_p V^2 theta_e, that of the load energy), voltages
        in V, the circuit's fields in SI [uJ, V]; empty for the resistor.
    """
    if "circuit" not in summary:
        return {}
    from ..circuits import make_circuit, to_si

    spec = dict(summary["circuit"])
    circuit = make_circuit(spec.pop("circuit"), **spec)
    uj = scales.energy(1.0, params.rho, params.theta_e) * 1e6
    out = {"circuit": to_si(circuit, circuit_scales(scales)),
           "circuit_loss_uj": summary["circuit_loss"] * uj,
           "voltage_v": summary["y"] * scales.V, "circuit_phase": summary["circuit_phase"],
           "circuit_events": summary["circuit_events"], "rms_voltage_v": None}
    if "storage_voltage" in summary:
        out["storage_voltage_v"] = summary["storage_voltage"] * scales.V
        out["stored_energy_uj"] = summary["stored_energy"] * uj
    return out


def _v(value, scale):
    return None if value is None else value * scale


def single_summary_si(summary: dict, params: Parameters, scales: Scales) -> dict:
    """The CLI's single-pluck keys in SI units (s, N s, mm, m/s, N, V, uJ).

    Force scale K W (K the modal stiffness), impulse K W T, energy as `Scales.energy`.

    Parameters
    ----------
    summary : dict
        ``SinglePluck.summary()`` [ND]: dimensionless values [T, W, W/T, V, E].
    params : Parameters
        The model that ran [ND] (its rho and theta_e convert the energy).
    scales : Scales
        The SI scales [ND].

    Returns
    -------
    dict
        separation_time_s [s], contact_end [ND], impulse_n_s [N s],
        release_displacement_mm [mm], release_velocity_m_per_s [m/s], max_contact_force_n
        [N], rms_voltage_v [V] (None stays None), rms_window_s [s], harvested_energy_uj
        [µJ], load_ohm [Ω]. The circuit's keys are `circuit_summary_si`'s.
    """
    K = scales.modal.modal_stiffness_n_per_m
    return {
        "separation_time_s": summary["separation_time"] * scales.T,
        "contact_end": summary["contact_end"],
        "impulse_n_s": summary["impulse"] * K * scales.W * scales.T,
        "release_displacement_mm": summary["release_displacement"] * scales.W * 1e3,
        "release_velocity_m_per_s": summary["release_velocity"] * scales.W / scales.T,
        "max_contact_force_n": summary["max_contact_force"] * K * scales.W,
        "rms_voltage_v": _v(summary["rms_voltage"], scales.V),
        "rms_window_s": [w * scales.T for w in summary["rms_window"]],
        "harvested_energy_uj": scales.energy(summary["harvested_energy"], params.rho,
                                             params.theta_e) * 1e6,
        "load_ohm": scales.load_ohm,
    }


def mode_summary_si(summary: dict, scales: Scales) -> dict:
    """The summary's keys of the beam's modes in SI (none for a run of the paper's model):
    ``modes`` [ND] and ``mode_energies_at_release_uj`` [µJ] (energy scale K W^2, K the
    modal stiffness: every energy of the model shares it, `Scales.energy`).

    Parameters
    ----------
    summary : dict
        ``SinglePluck.summary()`` or ``PeriodicPluck.summary()`` [ND].
    scales : Scales
        The SI scales [ND].

    Returns
    -------
    dict
        The keys above, or an empty dict [ND].
    """
    if "modes" not in summary:
        return {}
    e = scales.modal.modal_stiffness_n_per_m * scales.W**2 * 1e6
    return {"modes": summary["modes"],
            "mode_energies_at_release_uj": [v * e for v in summary["mode_energies_at_release"]]}


def periodic_summary_si(summary: dict, params: Parameters, scales: Scales) -> dict:
    """The CLI's periodic-run keys in SI units (N s, V, uJ).

    Parameters
    ----------
    summary : dict
        ``PeriodicPluck.summary()`` [ND]: dimensionless values [W/T, V, E].
    params : Parameters
        The model that ran [ND] (its rho and theta_e convert the energy).
    scales : Scales
        The SI scales [ND].

    Returns
    -------
    dict
        plucked_passes [ND], impulses_n_s (per plucked pass) [N s], rms_voltage_v [V] (None
        stays None), harvested_energy_uj [µJ], passes [ND], load_ohm [Ω], and the former
        names plucked_revolutions and revolutions [ND], kept for one release.
    """
    K = scales.modal.modal_stiffness_n_per_m
    return {
        "plucked_passes": summary["plucked_passes"],
        "impulses_n_s": [i * K * scales.W * scales.T for i in summary["impulses"]],
        "rms_voltage_v": _v(summary["rms_voltage"], scales.V),
        "harvested_energy_uj": scales.energy(summary["harvested_energy"], params.rho,
                                             params.theta_e) * 1e6,
        "passes": summary["passes"],
        "load_ohm": scales.load_ohm,
        # former names, kept for one release (docs/cli.md)
        "plucked_revolutions": summary["plucked_passes"],
        "revolutions": summary["passes"],
    }


def parameter_report(table, base: Parameters, load_ohm: float | None = None,
                     length_scale: float = DEFAULT_LENGTH_SCALE) -> dict:
    """Dimensional and dimensionless parameters of a harvester (a table, a Harvester or a
    harvester file; ``plectrum params``), with base's plectrum and damping.

    Parameters
    ----------
    table : str, os.PathLike or Harvester
        The harvester, as for `harvester` [ND].
    base : Parameters
        The plectrum and damping [ND].
    load_ohm : float, optional
        The load resistance [Ω]; default the one that gives ``base.rho``.
    length_scale : float, default 1e-4
        The length scale W [m].

    Returns
    -------
    dict
        Each value in the unit its key states [ND]: table and source; the `ModalModel`
        fields (Hz, rad/s, kg, N/m, F, N/V); natural_frequency_fe_hz [Hz] and
        fe_relative_difference [ND] (`hermite_fe_frequency`); e31_c_per_m2 [C/m^2];
        load_ohm [Ω]; eta, rho, theta_e, theta_e_with_factor_two, kappa [ND];
        contact_stiffness_n_per_m [N/m]; time_scale_s [s], length_scale_m [m],
        voltage_scale_v [V]; plectrum_radius_m and overlap_m [m]; clamp_strain_per_tip_mm
        and clamp_strain_per_tip_mm_static, strain per mm of tip deflection [1/mm].
    """
    h = harvester(table)
    params, scales = si_model(table, base, load_ohm, length_scale)
    mm = scales.modal
    fe = hermite_fe_frequency(h)
    return {
        "table": h.name,
        "source": h.source,
        **{k: v for k, v in mm.as_dict().items() if k != "harvester"},
        "natural_frequency_fe_hz": fe / (2 * math.pi),
        "fe_relative_difference": fe / mm.omega_n - 1.0,
        "e31_c_per_m2": h.e31,
        "load_ohm": scales.load_ohm,
        "eta": params.eta,
        "rho": params.rho,
        "theta_e": params.theta_e,
        "theta_e_with_factor_two": 2.0 * params.theta_e,
        "kappa": params.kappa,
        "contact_stiffness_n_per_m": params.kappa * mm.modal_stiffness_n_per_m,
        "time_scale_s": scales.T,
        "length_scale_m": scales.W,
        "voltage_scale_v": scales.V,
        "plectrum_radius_m": params.R * scales.W,
        "overlap_m": params.w_d * scales.W,
        "clamp_strain_per_tip_mm": clamp_strain_per_tip(h) * 1e-3,
        "clamp_strain_per_tip_mm_static": clamp_strain_per_tip(h, "static") * 1e-3,
    }
