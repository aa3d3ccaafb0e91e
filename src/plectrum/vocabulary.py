"""The one vocabulary of every table and result plectrum writes (docs/architecture.md,
"Vocabulary").

Each name means one thing wherever it appears: a series, an event log, the contact episodes,
the per-pass table of a periodic run, a sweep of single plucks (the same columns for every
method), the batch kernel's arrays, a design map, and the command line's ``--json`` keys.
``tests/test_vocabulary.py`` checks every public output against `VOCABULARY` and the
table in docs/architecture.md against it, so a new column must be named here first.

Units are the paper's dimensionless ones (eq. 6-9): time tau, displacement x (the tip
displacement over its scale), voltage y, force in the units of x (f = kappa delta), energy in
the units of the stored energy E = x'^2/2 + x^2/2 + ... (the load energy is
int (rho/theta_e) y^2 dt), power energy per unit tau. SI outputs (``--units si``,
`plectrum.physical`) carry their unit in the name (``_s``, ``_mm``, ``_uj``, ...).
"""

from __future__ import annotations

__all__ = ["ALIASES", "VOCABULARY", "describe"]

# name -> (meaning, unit)
VOCABULARY = {
    # time series
    "t": ("time", "tau"),
    "x": ("tip displacement", "x"),
    "v": ("tip velocity x'", "x/tau"),
    "y": ("piezo voltage", "y"),
    "u": ("plectrum position R sin(omega t + phi0) (N plectra: the one nearest the zone)",
          "x"),
    "force": ("contact force f = kappa (u - x) in contact, else 0", "force"),
    "power": ("load power (rho/theta_e) y^2", "power"),
    "impulse": ("integral of the contact force (cumulative in a series; over the row's "
                "contacts elsewhere)", "force tau"),
    "harvested_energy": ("energy into the circuit's sink from t = 0: the resistor's load "
                         "energy int (rho/theta_e) y^2 dt, a battery's y_b int |dq|, a storage "
                         "capacitor's load energy, SECE's extractions (cumulative in a series; "
                         "the whole run in a summary or map row)", "energy"),
    # events
    "kind": ("event kind code (plectrum.kernels.contact: ZONE_ENTRY ... SWITCH)", "code"),
    "event": ("event name: zone_entry, zone_exit, contact_start, loss, geometric; a circuit's "
              "conduction_start, conduction_end, switch", "name"),
    "pass": ("pass of the plectrum through the contact zone, numbered from 1", "count"),
    "dissipated": ("damping loss int eta x'^2 dt, from t = 0", "energy"),
    # episodes, passes, single plucks
    "contact_start": ("time contact starts (a pass: its first episode's start)", "tau"),
    "separation_time": ("time the beam leaves the plectrum (a pass or pluck: the end of its "
                        "last contact episode)", "tau"),
    "contact_end": ("how the (last) contact ended: loss (delta crosses 0 downward) or "
                    "geometric (the plectrum leaves the zone in contact); '' if no contact",
                    "name"),
    "max_contact_force": ("largest contact force (0 if no contact)", "force"),
    "beam_work": ("work of the contact force on the beam, int f x' dt", "energy"),
    "plectrum_work": ("work done by the plectrum drive, int f u' dt (beam_work plus the "
                      "contact spring's energy kappa delta^2/2 at geometric releases)",
                      "energy"),
    "release_x": ("x at the (last) separation", "x"),
    "release_v": ("x' at the (last) separation", "x/tau"),
    "release_y": ("y at the (last) separation", "y"),
    "zone_entry": ("time the plectrum enters the zone", "tau"),
    "zone_exit": ("time the plectrum leaves the zone", "tau"),
    "plucked": ("the pass had a contact", "bool"),
    "n_contacts": ("contact episodes in the pass", "count"),
    "pass_harvested_energy": ("load energy from the pass's zone entry to the next pass's "
                              "(the last pass: to the end of the run)", "energy"),
    # sweeps and summaries
    "speed": ("plucking speed v_p = R omega", "x/tau"),
    "w_d": ("overlap length", "x"),
    "omega": ("plectrum rotation rate", "1/tau"),
    "rms_voltage": ("RMS of y over the window (default: the whole run)", "y"),
    "rms_window": ("the RMS voltage's time window", "tau"),
    "impulses": ("impulse of each plucked pass", "force tau"),
    "plucked_passes": ("the passes that plucked (a list, or comma-separated in a table)",
                       "count"),
    "passes": ("number of passes of the run", "count"),
    "revolutions": ("number of passes simulated (a run's parameter)", "count"),
    "release_displacement": ("x at the last separation (single pluck JSON)", "x"),
    "release_velocity": ("x' at the last separation (single pluck JSON)", "x/tau"),
    # batch and design maps
    "max_displacement": ("max |x| over the run", "x"),
    "max_clamp_curvature": ("peak of the clamp curvature sum c_i q_i over the run (mode 1's per "
                            "tip deflection; one mode: max |x|), from the dense output with the "
                            "beam's modes", "x"),
    "t_end": ("end time of the run (periodic: last zone exit + half a pass period)", "tau"),
    "ok": ("the batch kernel's run succeeded (else its per-pass rows are NaN)", "bool"),
    "method": ("the method that computed the row: rk, taylor, exact, mdtm", "name"),
    "zone": ("contact zone: rising or symmetric", "name"),
    "n_plucked": ("number of plucked passes", "count"),
    "pluck_fraction": ("plucked passes / passes", "1"),
    "pattern": ("plucking pattern after the transient: every, every 2nd, 2 in 5, ...",
                "name"),
    "pattern_period": ("period of the pattern in passes (0: no pass plucks, -1: irregular)",
                       "count"),
    "energy_per_pass": ("harvested_energy / passes", "energy"),
    "energy_per_pluck": ("harvested_energy / plucked passes", "energy"),
    "mean_power": ("harvested_energy / t_end", "power"),
    "efficiency": ("harvested_energy / plectrum_work", "1"),
    "single_pluck_energy": ("load energy of one pluck from rest over a fixed window",
                            "energy"),
    "entry_delta": ("indentation delta = u - x at the pass's zone entry", "x"),
    "entry_margin": ("min over passes 2..N of |entry_delta| / w_d (pass 1, the pluck from "
                     "rest, excluded; NaN with one pass)", "1"),
    "fragile": ("entry_margin below the map's fragile_margin: a pass a tiny perturbation "
                "flips", "bool"),
    "converged": ("an independent recomputation (exact: taylor at rtol 1e-12; taylor: at "
                  "rtol/100) gives the same plucked passes and mean_power within 1e-6 "
                  "relative", "bool"),
    "check_mean_power": ("mean_power of the independent recomputation", "power"),
    "band_mean_power": ("mean of mean_power over the speed band omega (1 + s), s in "
                        "linspace(-b, b, band_points)", "power"),
    "band_min_power": ("minimum of mean_power over the speed band", "power"),
    "band_max_contact_force": ("largest max_contact_force over the speed band", "force"),
    "band_max_displacement": ("largest max_displacement over the speed band", "x"),
    "band_max_clamp_curvature": ("largest max_clamp_curvature over the speed band", "x"),
    "band_min_pluck_fraction": ("smallest pluck_fraction over the speed band", "1"),
    "refined": ("the row is an adaptive refinement point between two grid columns", "bool"),
    "n_plectra": ("plectra evenly spaced on the rotor (N zone passes per revolution)",
                  "count"),
    "exact": ("the exact method computed the cell (else taylor or the given method)",
              "bool"),
    # interface circuits (plectrum.circuits)
    "circuit": ("the interface circuit and its fields (resistor, battery, storage, sece, "
                "sshi)", "name"),
    "circuit_loss": ("energy the circuit dissipated from t = 0: diode drops, SSHI "
                     "inversions, SECE's inefficiency", "energy"),
    "storage_voltage": ("the storage capacitor's voltage y_s", "y"),
    "stored_energy": ("the storage capacitor's energy c_s y_s^2 / (2 theta_e)", "energy"),
    "circuit_phase": ("the circuit's phase: 0 blocked, +1 / -1 conducting on that side",
                      "code"),
    "circuit_events": ("number of the circuit's events (conduction starts and ends, "
                       "switches)", "count"),
}

# Former names of public keys, kept as aliases for one release: old -> new.
ALIASES = {
    "plucked_revolutions": "plucked_passes",  # PeriodicPluck, periodic --json
    "revolutions": "passes",  # periodic --json's count of passes
}


def describe(name: str) -> str:
    """'meaning [unit]' of a column name.

    Parameters
    ----------
    name : str
        A key of `VOCABULARY` [ND] (aliases in `ALIASES` are not resolved).

    Returns
    -------
    str
        ``"<meaning> [<unit>]"`` [ND], the unit in the vocabulary's own names (tau, x, y,
        energy, ...).

    Raises
    ------
    KeyError
        An unknown name (the error names it).
    """
    meaning, unit = VOCABULARY[name]
    return f"{meaning} [{unit}]"
