"""The plectrum command: single plucks, periodic plucking, sweeps and the tabulated harvesters.

Stable contract (scripts depend on it): the flags and the JSON keys of single and periodic
stay; --json prints one JSON object on stdout; bad input prints one line on stderr naming the
parameter and exits with status 2, before anything is computed.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import warnings
from pathlib import Path

from . import environment
from .options import DEFAULT_ATOL, DEFAULT_RTOL, FRAGILE_MARGIN, METHODS, ZONES
from .parameters import ZONES_OVERLAP, ParameterError, baseline

__all__ = ["CliError", "DESCRIPTION", "EPILOG", "OPTION_OF", "PLOT_SUFFIXES", "SI_PLOT_COLUMNS",
           "SWEEP_METHODS", "TABLES", "TABLE_SUFFIXES", "build_parser", "check_output", "main",
           "si_series"]

TABLE_SUFFIXES = (".parquet", ".csv")
PLOT_SUFFIXES = (".png", ".pdf")
SWEEP_METHODS = METHODS
TABLES = ("1", "A1")

# library field -> the option that sets it, so a library message names what the user typed
OPTION_OF = {"eta": "--eta", "gamma": "--gamma", "kappa": "--kappa", "R": "--radius",
             "omega": "--omega", "phi0": "--phase", "w_d": "--overlap", "rho": "--rho",
             "theta_e": "--theta-e", "speed": "--speed", "t_end": "--t-end",
             "n_samples": "--samples", "revolutions": "--revolutions", "zone": "--zone",
             "method": "--method", "rtol": "--rtol", "atol": "--atol",
             "dt_sample": "--dt-sample", "load_ohm": "--load", "table": "--table",
             "units": "--units", "sweep": "--speeds/--overlaps/--omegas",
             "rms_window": "--t-end", "plucks": "--speeds/--overlaps", "runs": "--omegas"}

DESCRIPTION = """\
Simulate the plucked piezoelectric harvester of Sensors 2023, 23(13), 5978: a Duffing beam
(x'' + eta x' + x + gamma x^3 - y = f) coupled to a load circuit (y' + rho y + theta_e x' = 0),
plucked by a plectrum u = R sin(omega t + phi0) with the contact force f = kappa (u - x).
Quantities are dimensionless unless --units si. Run 'plectrum COMMAND --help' for the options
of each command.
"""

EPILOG = """\
examples:
  plectrum single --speed 24 --json
  plectrum single --speed 15 --overlap 3 --gamma 0.01 --t-end 500 --out pluck.parquet
  plectrum periodic --omega 0.17 --revolutions 5 --zone rising --plot run.png
  plectrum sweep --speeds 5:60:56 --out speeds.csv
"""


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit status 2, no usage dump
        self.exit(2, f"plectrum: error: {message}\n")


class _Formatter(argparse.RawDescriptionHelpFormatter):
    def __init__(self, prog):
        super().__init__(prog, max_help_position=30, width=100)


class CliError(Exception):
    """A bad command line found after parsing: ``option`` names it."""

    def __init__(self, option: str, message: str):
        self.option = option
        super().__init__(f"{option}: {message}")


# --- argument types -----------------------------------------------------------------------


def _finite(text):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"not finite: {text!r}")
    return value


def _positive(text):
    value = _finite(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be > 0: {text!r}")
    return value


def _count(text):
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
    return value


def _grid(text):
    """MIN:MAX:N (N evenly spaced values) or a comma-separated list."""
    import numpy as np

    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise argparse.ArgumentTypeError(f"not MIN:MAX:N: {text!r}")
        lo, hi = _finite(parts[0]), _finite(parts[1])
        n = _count(parts[2])
        if n < 1:
            raise argparse.ArgumentTypeError(f"N must be >= 1: {text!r}")
        if n > 10_000_000:
            raise argparse.ArgumentTypeError(f"N must be <= 10000000: {text!r}")
        return np.linspace(lo, hi, n)
    values = [_finite(v) for v in text.split(",") if v.strip()]
    if not values:
        raise argparse.ArgumentTypeError(f"empty grid: {text!r}")
    return np.array(values)


def _wrap(text):
    import textwrap

    return textwrap.fill(text, 96)


def _d(text, default):
    return f"{text} (default: {default})"


# --- the parser ---------------------------------------------------------------------------


def _model_options(sub, base, phase: bool):
    g = sub.add_argument_group("model parameters (dimensionless, eqs. 6-9)")
    g.add_argument("--eta", type=_finite, metavar="ETA",
                   help=_d("viscous damping eta = 2 zeta, >= 0", base.eta))
    g.add_argument("--gamma", type=_finite, metavar="G",
                   help=_d("cubic (Duffing) stiffness gamma", base.gamma))
    g.add_argument("--kappa", type=_finite, metavar="K",
                   help=_d("contact stiffness kappa, > 0", base.kappa))
    g.add_argument("--radius", type=_finite, metavar="R",
                   help=_d("plectrum radius R, > 0", base.R))
    g.add_argument("--overlap", type=_finite, metavar="W",
                   help=_d("overlap length w_d, 0 < w_d < R", base.w_d))
    g.add_argument("--rho", type=_finite, metavar="RHO",
                   help=_d("circuit constant rho = 1/(R_load C_p omega_n), > 0", base.rho))
    g.add_argument("--theta-e", type=_finite, metavar="TH",
                   help=_d("electromechanical coupling theta_e, > 0", base.theta_e))
    if phase:
        g.add_argument("--phase", type=_finite, default=0.0, metavar="PHI0",
                       help=_d("plectrum phase phi0 at t = 0, radians, |PHI0| <= 1e6", 0.0))


def _solver_options(sub, methods=METHODS, default="rk"):
    g = sub.add_argument_group("solver")
    g.add_argument("--method", default=default, choices=methods,
                   help=_d("rk: Dormand-Prince 5(4); taylor: multistage DTM; mdtm: the "
                           "paper's Laplace-Pade closed form (gamma >= 0; refused outside its "
                           "measured domain, warns when its error estimate exceeds 1e-3); "
                           "exact: every phase in closed form (gamma = 0 only; sweeps of single "
                           "plucks run as one parallel kernel)", default))
    g.add_argument("--rtol", type=_finite, default=DEFAULT_RTOL,
                   help=_d("relative tolerance (rk: 1e-14 ... 1e-3, taylor: 1e-16 ... 1e-3)",
                           DEFAULT_RTOL))
    g.add_argument("--atol", type=_finite, default=DEFAULT_ATOL,
                   help=_d("absolute tolerance (1e-18 ... 1e-3)", DEFAULT_ATOL))


def _output_options(sub, series: bool):
    g = sub.add_argument_group("output")
    g.add_argument("--json", action="store_true", help="print one JSON object on stdout "
                   "instead of the aligned key-value lines")
    what = "the time series" if series else "the sweep table"
    g.add_argument("--out", metavar="FILE", help=f"write {what} to FILE.parquet or FILE.csv "
                   "(parameters and method in the Parquet metadata or a FILE.csv.meta.json "
                   "sidecar); the directory must exist (default: no file)")
    if series:
        g.add_argument("--plot", metavar="FILE", help="draw displacement, plectrum, voltage "
                       "and power against time into FILE.png or FILE.pdf (default: no plot)")


def _si_options(sub):
    g = sub.add_argument_group("tabulated harvester (SI units)")
    g.add_argument("--units", default="nd", choices=("nd", "si"),
                   help=_d("nd: dimensionless; si: run the harvester of --table (its rho and "
                           "theta_e from the stepped-beam model) and report in s, mm, N, V, uJ; "
                           "--out then writes the series in SI with unit-suffixed columns",
                           "nd"))
    g.add_argument("--table", choices=TABLES, help="harvester table of the paper for --units "
                   "si: 1 (Table 1) or A1 (Table A1, Appendix A) (default: none; required with "
                   "--units si)")
    g.add_argument("--load", type=_positive, metavar="OHMS",
                   help="load resistance in ohm for --units si (default: the load that gives "
                        "rho = 4.78, the paper's value)")


# --circuit: the options of each circuit (plectrum.circuits) -> the circuit's field
CIRCUIT_FIELDS = {
    "resistor": {},
    "battery": {"battery_voltage": "voltage", "diode_drop": "diode_drop"},
    "storage": {"storage_capacitance": "capacitance_ratio", "storage_load": "load",
                "storage_voltage": "voltage0", "diode_drop": "diode_drop"},
    "sece": {"efficiency": "efficiency"},
    "sshi": {"inversion": "inversion", "battery_voltage": "voltage", "diode_drop": "diode_drop"},
}
CIRCUIT_OPTION = {"battery_voltage": "--battery-voltage", "diode_drop": "--diode-drop",
                  "storage_capacitance": "--storage-capacitance",
                  "storage_load": "--storage-load", "storage_voltage": "--storage-voltage",
                  "efficiency": "--efficiency", "inversion": "--inversion"}


def _circuit_options(sub, always_si: bool = False):
    """The --circuit options; ``always_si``: the command works in SI (design), so the values
    are volts, uF and kOhm without --units."""
    def unit(si_unit, extra=""):
        return f"({si_unit}{extra})" if always_si else f"({si_unit} with --units si{extra})"

    from .options import circuit_methods

    runs = ", ".join(circuit_methods("map" if always_si else "single"))
    title = f"interface circuit (methods {runs}; values in V, uF, kOhm)" \
        if always_si else f"interface circuit (methods {runs})"
    g = sub.add_argument_group(title)
    g.add_argument("--circuit", default="resistor", choices=tuple(CIRCUIT_FIELDS),
                   help=_d("what the piezo feeds: resistor (the load resistor, eq. 7); "
                           "battery (a diode bridge into a constant voltage); storage (a bridge "
                           "into a capacitor with a load across it); sece (synchronous charge "
                           "extraction at each extremum of x); sshi (the battery bridge with "
                           "a synchronised inversion y -> -q y)", "resistor"))
    g.add_argument("--battery-voltage", type=_finite, metavar="YB",
                   help=f"battery and sshi: the sink voltage y_b > 0 {unit('V')} "
                   "(default: none; required by those circuits)")
    g.add_argument("--diode-drop", type=_finite, metavar="YD",
                   help=f"battery, storage, sshi: the bridge's diode drop y_d >= 0 {unit('V')} "
                   "(default: 0, ideal diodes)")
    g.add_argument("--storage-capacitance", type=_finite, metavar="CS",
                   help="storage: the capacitor, c_s = C_s / C_p > 0 " + unit("uF")
                   + " (default: none; required by storage)")
    g.add_argument("--storage-load", type=_finite, metavar="RHOS",
                   help="storage: the load across the capacitor, rho_s = 1/(R_s C_p omega_n) "
                   ">= 0 " + unit("kOhm", ", 0 = none") + " (default: 0, no load)")
    g.add_argument("--storage-voltage", type=_finite, metavar="YS0",
                   help=f"storage: the capacitor's voltage at t = 0, >= 0 {unit('V')} "
                   "(default: 0)")
    g.add_argument("--efficiency", type=_finite, metavar="E",
                   help="sece: the share of each extraction harvested, 0 < E <= 1 "
                   "(default: 1)")
    g.add_argument("--inversion", type=_finite, metavar="Q",
                   help="sshi: the inversion factor q in [0, 1) (q = exp(-pi / (2 Q_L)) "
                   "for an inductor of quality factor Q_L) (default: none; required by sshi)")


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("plectrum")
    except PackageNotFoundError:  # pragma: no cover - running from a bare source tree
        from . import __version__

        return __version__


def _device_options(sub):
    g = sub.add_argument_group("your own device (SI units; instead of --speed or --omega)")
    g.add_argument("--harvester", metavar="FILE",
                   help="device file (YAML), or a built-in name: "
                   + ", ".join(_builtin_harvesters()) + "; runs it at --rpm and --overlap-mm "
                   "and reports in SI, with the peak clamp strain and the file's limits "
                   "(default: none)")
    g.add_argument("--rpm", type=_positive, metavar="R",
                   help="rotor speed [rpm] (default: none; required with --harvester)")
    g.add_argument("--overlap-mm", type=_positive, metavar="W",
                   help="overlap of plectrum and beam tip [mm] (default: none; required with "
                   "--harvester)")
    g.add_argument("--load-kohm", type=_positive, metavar="R",
                   help="load resistance [kOhm] (default: the file's load_kohm)")
    g.add_argument("--plectra", type=_count, metavar="N",
                   help="plectra evenly spaced on the rotor (default: the file's rotor)")
    g.add_argument("--modes", type=_count, metavar="N",
                   help="bending modes of the beam (default: every mode the Euler-Bernoulli "
                   "beam resolves for the file, plectrum.physical.max_modes; 1 is the paper's "
                   "model; more than 1 runs with --method rk or taylor)")


def _add_single(subs, base):
    single = subs.add_parser("single", help="one pluck of the beam at rest",
                             description=_wrap("One pluck of the beam at rest; time tau = 0 at "
                             "first contact (u = 0, rising). Prints separation_time, contact_end, "
                             "impulse, release_displacement, release_velocity, "
                             "max_contact_force, rms_voltage, rms_window, harvested_energy."),
                             formatter_class=_Formatter)
    single.add_argument("--speed", type=_finite, metavar="V",
                        help="plucking speed v_p = R omega, > 0 (omega = V/R at fixed R) "
                        "(default: none; required unless --harvester)")
    single.add_argument("--t-end", type=_finite, default=500.0, metavar="T",
                        help=_d("end time; the RMS voltage is taken over (0, T)", 500.0))
    single.add_argument("--samples", type=_count, default=5001, metavar="N",
                        help=_d("samples of the time series on [0, T]", 5001))
    _model_options(single, base, phase=False)
    _solver_options(single)
    _circuit_options(single)
    _si_options(single)
    _device_options(single)
    _output_options(single, series=True)


def _add_periodic(subs, base):
    periodic = subs.add_parser("periodic", help="periodic plucking from rest",
                               description=_wrap("Beam at rest at t = 0, plectrum at phase phi0; "
                               "the passes through the contact zone are numbered 1, 2, ... "
                               "Prints plucked_passes, impulses, rms_voltage, "
                               "harvested_energy, revolutions."), formatter_class=_Formatter)
    periodic.add_argument("--omega", type=_finite, metavar="W",
                          help="plectrum angular frequency omega, > 0 (default: none; "
                          "required unless --harvester)")
    periodic.add_argument("--revolutions", type=_count, default=5, metavar="N",
                          help=_d("zone passes to simulate", 5))
    periodic.add_argument("--zone", default="rising", choices=ZONES,
                          help=_d("contact zone: rising = 0 <= u <= w_d on the rising side "
                                  "(eq. 24), symmetric = |u| <= w_d (eq. 25)", "rising"))
    periodic.add_argument("--t-end", type=_finite, metavar="T",
                          help="end time (default: half a period after the last pass)")
    periodic.add_argument("--dt-sample", type=_finite, default=0.1, metavar="DT",
                          help=_d("sample spacing of the time series", 0.1))
    _model_options(periodic, base, phase=True)
    _solver_options(periodic)
    _circuit_options(periodic)
    _si_options(periodic)
    _device_options(periodic)
    _output_options(periodic, series=True)


def _add_sweep(subs, base):
    sweep = subs.add_parser("sweep", help="many single plucks (speed, overlap grids) or "
                            "periodic runs (omega grid), one row each",
                            description=_wrap("A grid of runs, one table row each. --speeds and/or "
                            "--overlaps: single plucks (both: the Cartesian grid); --omegas: "
                            "periodic runs from rest. A grid is MIN:MAX:N (N evenly spaced "
                            "values) or a comma-separated list. Without --out the table is "
                            "printed as CSV (or as one JSON object with --json). A progress "
                            "bar goes to stderr."), formatter_class=_Formatter)
    grids = sweep.add_argument_group("grids (at least one)")
    grids.add_argument("--speeds", type=_grid, metavar="GRID",
                       help="plucking speeds v_p = R omega of single plucks (default: none)")
    grids.add_argument("--overlaps", type=_grid, metavar="GRID",
                       help="overlap lengths w_d of single plucks, at the --speed (default: "
                       "none)")
    grids.add_argument("--omegas", type=_grid, metavar="GRID",
                       help="plectrum frequencies of periodic runs (default: none)")
    sweep.add_argument("--speed", type=_finite, metavar="V",
                       help=_d("plucking speed of an --overlaps sweep", base.plucking_speed))
    sweep.add_argument("--t-end", type=_finite, default=500.0, metavar="T",
                       help=_d("end time of each single pluck", 500.0))
    sweep.add_argument("--revolutions", type=_count, default=5, metavar="N",
                       help=_d("zone passes of each periodic run (--omegas)", 5))
    sweep.add_argument("--zone", default="rising", choices=ZONES,
                       help=_d("contact zone of the periodic runs", "rising"))
    sweep.add_argument("--no-progress", action="store_true", help="no progress bar")
    _model_options(sweep, base, phase=True)
    _solver_options(sweep, SWEEP_METHODS)
    _circuit_options(sweep)
    _output_options(sweep, series=False)


def _add_params(subs):
    params = subs.add_parser("params", help="dimensional and dimensionless parameters of a "
                             "tabulated harvester", description=_wrap("The dimensional chain of a "
                             "harvester of the paper: natural frequency (determinant and "
                             "finite elements), modal mass and stiffness, C_p, theta, and eta, "
                             "rho, theta_e, the scales T, W, V."), formatter_class=_Formatter)
    which = params.add_mutually_exclusive_group(required=True)
    which.add_argument("--table", choices=TABLES,
                       help="harvester table of the paper: 1 (Table 1) or A1 (Table A1, "
                       "Appendix A) (default: none; give --table or --harvester)")
    which.add_argument("--harvester", metavar="FILE",
                       help="a harvester file (YAML; config/harvesters/ has examples), or a "
                       "built-in name: " + ", ".join(_builtin_harvesters())
                       + " (default: none; give --table or --harvester)")
    params.add_argument("--load", type=_positive, metavar="OHMS",
                        help="load resistance in ohm (default: the load that gives rho = 4.78, "
                        "the paper's value)")
    params.add_argument("--json", action="store_true", help="print one JSON object on stdout")


def _builtin_harvesters():
    return ("1", "A1", "pzt5h")  # plectrum.physical.BUILTIN (not imported: --help stays light)


def _add_design(subs):
    d = subs.add_parser("design", help="the design map of your own harvester in SI (rpm x "
                        "overlap in mm)", description=_wrap(
                            "The pluck map of a device (a harvester file with its rotor, load "
                            "and limits) over rotation speed and overlap, in SI: mean power "
                            "(mW), energy per pluck (uJ), power density (mW/cm^3), peak "
                            "contact force (N), tip displacement (mm), peak clamp strain, "
                            "which cells meet the file's limits, and which are fragile (a "
                            f"pass decided by a margin below {100 * FRAGILE_MARGIN:g} % of the "
                            "overlap). With "
                            "--speed-band every cell is also run across omega (1 + s), "
                            "|s| <= band, and the best cell is the best band mean. A grid "
                            "is MIN:MAX:N or a comma-separated list."),
                        formatter_class=_Formatter)
    d.add_argument("--harvester", required=True, metavar="FILE",
                   help="device file (YAML), or a built-in name: "
                   + ", ".join(_builtin_harvesters()))
    d.add_argument("--rpm", type=_grid, required=True, metavar="GRID",
                   help="rotation speeds [rpm]")
    d.add_argument("--overlap-mm", type=_grid, required=True, metavar="GRID",
                   help="overlaps of plectrum and beam tip [mm]")
    d.add_argument("--load-kohm", type=_positive, metavar="R",
                   help="load resistance [kOhm] (default: the file's load_kohm)")
    d.add_argument("--plectra", type=_count, metavar="N",
                   help="plectra evenly spaced on the rotor (default: the file's rotor)")
    d.add_argument("--modes", type=_count, metavar="N",
                   help="bending modes of the beam; the clamp strain is every mode's "
                   "(default: every mode the Euler-Bernoulli beam resolves for the file, "
                   "plectrum.physical.max_modes; 1, the paper's model, runs in closed form, "
                   "more than 1 runs every cell by taylor)")
    d.add_argument("--speed-band", type=_finite, default=0.0, metavar="B",
                   help=_d("relative half-width of the speed band, e.g. 0.05 for +-5 %% "
                           "(0: nominal speeds only)", 0.0))
    d.add_argument("--band-points", type=_count, default=9, metavar="N",
                   help=_d("speeds per band", 9))
    d.add_argument("--revolutions", type=_count, default=30, metavar="N",
                   help=_d("zone passes of each cell", 30))
    d.add_argument("--zone", default="rising", choices=ZONES,
                   help=_d("contact zone", "rising"))
    d.add_argument("--check", action="store_true", help="recompute every cell independently "
                   "and report 'converged' (a taylor run per cell: several times the map's "
                   "own time)")
    d.add_argument("--no-progress", action="store_true", help="no progress bar")
    _circuit_options(d, always_si=True)
    g = d.add_argument_group("output")
    g.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    g.add_argument("--out", metavar="FILE", help="write the map to FILE.csv or FILE.parquet "
                   "(default: none)")
    g.add_argument("--plot", metavar="FILE", help="draw the power map into FILE.png or FILE.pdf "
                   "(default: none)")


def build_parser() -> argparse.ArgumentParser:
    """The ``plectrum`` command's parser: the commands single, periodic, sweep, params and
    design, in that order in ``--help``, their defaults the library's `baseline`.

    Returns
    -------
    argparse.ArgumentParser
        The parser [ND]; a usage error prints one line and exits with status 2.
    """
    # the defaults shown in --help are the library's baseline, so the help cannot drift from it
    base = baseline()
    parser = _Parser(prog="plectrum", description=DESCRIPTION, epilog=EPILOG,
                     formatter_class=_Formatter)
    parser.add_argument("--version", action="version",
                        version=f"plectrum {_version()} ({environment.version_line()})")
    subs = parser.add_subparsers(dest="command", required=True, parser_class=_Parser,
                                 metavar="COMMAND")
    # the order of the calls is the order of the commands in --help
    _add_single(subs, base)
    _add_periodic(subs, base)
    _add_sweep(subs, base)
    _add_params(subs)
    _add_design(subs)
    return parser


# --- checks before any compute ------------------------------------------------------------


def check_output(option: str, path, suffixes) -> Path | None:
    """An output file that can be written: known suffix, existing writable directory, not a
    directory itself. Checked before the simulation runs.

    The directory is probed by creating (and removing) a temporary file in it.

    Parameters
    ----------
    option : str
        The option that gave the file, for the error [ND] (e.g. ``--out``).
    path : str, os.PathLike or None
        The file [ND]; None: no output asked for.
    suffixes : sequence of str
        The accepted suffixes, lower case [ND] (e.g. `TABLE_SUFFIXES`, `PLOT_SUFFIXES`).

    Returns
    -------
    pathlib.Path or None
        The file [ND]; None if ``path`` is None.

    Raises
    ------
    CliError
        An empty name, an unknown suffix, a directory, a missing or unwritable directory,
        an existing file that is not writable.
    """
    if path is None:
        return None
    if not str(path).strip():
        raise CliError(option, "empty file name")
    p = Path(path)
    if p.suffix.lower() not in suffixes:
        raise CliError(option, f"{str(path)!r} must end in {' or '.join(suffixes)}")
    if p.is_dir():
        raise CliError(option, f"{str(path)!r} is a directory, not a file")
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.exists():
        raise CliError(option, f"directory {str(parent)!r} does not exist (create it first)")
    if not parent.is_dir():
        raise CliError(option, f"{str(parent)!r} is not a directory")
    if p.exists() and not os.access(p, os.W_OK):
        raise CliError(option, f"{str(path)!r} exists and is not writable")
    try:  # a real probe: permissions, read-only mounts and pseudo file systems alike
        import tempfile

        with tempfile.NamedTemporaryFile(dir=parent, prefix=".plectrum-probe-"):
            pass
    except OSError as exc:
        raise CliError(option, f"directory {str(parent)!r} is not writable "
                       f"({exc.strerror or exc})") from None
    return p


def _params(args):
    changes = {}
    for opt, name in (("eta", "eta"), ("gamma", "gamma"), ("kappa", "kappa"), ("radius", "R"),
                      ("overlap", "w_d"), ("rho", "rho"), ("theta_e", "theta_e"),
                      ("phase", "phi0")):
        value = getattr(args, opt, None)
        if value is not None:
            changes[name] = value
    return baseline(**changes)


_DEVICE_OPTIONS = ("rpm", "overlap_mm", "load_kohm", "plectra", "modes")
_FILE_SETS = ("eta", "gamma", "kappa", "radius", "overlap", "rho", "theta_e")


def _device_params(args):
    """--harvester: the device's model at --rpm and --overlap-mm (and --load-kohm,
    --plectra), its SI scales and the device; every refusal names the option given."""
    from .design import devices

    if args.units != "nd" or args.table is not None or args.load is not None:
        raise CliError("--harvester", "runs its device in SI by itself: drop --units, "
                       "--table and --load (--load-kohm sets its load)")
    for opt in _FILE_SETS:
        if getattr(args, opt, None) is not None:
            raise CliError(f"--{opt.replace('_', '-')}", "is set by the device file "
                           "(--harvester)")
    drive = "--speed" if args.command == "single" else "--omega"
    if getattr(args, drive[2:]) is not None:
        raise CliError(drive, "is set by --rpm with --harvester")
    for opt in ("rpm", "overlap_mm"):
        if getattr(args, opt) is None:
            raise CliError(f"--{opt.replace('_', '-')}", "is required with --harvester")
    device = _device(args.harvester)
    try:
        params, scales = devices.device_model(device, args.rpm, args.overlap_mm,
                                              args.load_kohm, args.plectra)
        if getattr(args, "phase", None):
            params = params.replace(phi0=args.phase)
    except devices.DesignInputError as exc:
        raise CliError(_design_option(exc.name, args, exc.reason), str(exc)) from None
    except ParameterError as exc:
        raise CliError("--phase" if exc.name == "phi0" else "--harvester", str(exc)) from None
    return params, scales, device


def _si(args, params):
    from . import physical

    for opt in _DEVICE_OPTIONS:
        if getattr(args, opt, None) is not None:
            raise CliError(f"--{opt.replace('_', '-')}", "needs --harvester (a device file)")
    drive = "--speed" if args.command == "single" else "--omega"
    if getattr(args, drive[2:]) is None:
        raise CliError(drive, "is required (or --harvester with --rpm and --overlap-mm)")

    if args.units != "si":
        if args.table is not None or args.load is not None:
            raise CliError("--units", "--table and --load need --units si")
        return params, None
    if args.table is None:
        raise CliError("--table", "is required with --units si (1 or A1)")
    for opt in ("rho", "theta_e"):
        if getattr(args, opt) is not None:
            raise CliError(f"--{opt.replace('_', '-')}", "is set by --table and --load with "
                           "--units si")
    return physical.si_model(args.table, params, args.load)


def _circuit(args, scales=None):
    """The --circuit and its options as a plectrum.circuits circuit (None: the resistor of
    --rho); SI values (``scales``: physical.circuit_scales) are converted. Checked before any
    compute: an option of another circuit, a missing or out-of-range value, each names its
    option."""
    from . import circuits

    name = getattr(args, "circuit", "resistor")
    own = CIRCUIT_FIELDS[name]
    for dest, option in CIRCUIT_OPTION.items():
        if getattr(args, dest, None) is not None and dest not in own:
            users = [c for c, f in CIRCUIT_FIELDS.items() if dest in f]
            raise CliError(option, f"is an option of --circuit {' or '.join(users)}, not of "
                           f"--circuit {name}")
    if circuits.CIRCUITS[name].is_resistor:  # the resistor of --rho
        return None
    values = {field: getattr(args, dest) for dest, field in own.items()
              if getattr(args, dest) is not None}
    if name == "storage":
        values.setdefault("load", 0.0)  # the help's default: no resistor across it
    option_of = {field: CIRCUIT_OPTION[dest] for dest, field in own.items()}
    try:
        if scales is None:
            return circuits.make_circuit(name, **values)
        si = dict(values)
        if si.get("load", 0.0) < 0.0:
            raise ParameterError(f"{name}.load", si["load"], "must be >= 0 kOhm")
        if "load" in si:  # kOhm; 0: no resistor across the capacitor
            si["load"] = si["load"] * 1e3 if si["load"] > 0.0 else math.inf
        if "capacitance_ratio" in si:
            si["capacitance_ratio"] *= 1e-6  # uF
        if "inversion" in si:
            si["inversion_q"] = si.pop("inversion")
        return circuits.from_si(name, scales, **si)
    except ParameterError as exc:
        field = exc.name.split(".")[-1]
        raise CliError(option_of.get(field, "--circuit"), str(exc)) from None


def _print(summary: dict, as_json: bool):
    if as_json:
        print(json.dumps(summary))
        return
    width = max(len(k) for k in summary)
    for key, value in summary.items():
        print(f"{key:<{width}}  {value}")


def si_series(series, params, scales):
    """The dimensionless series in SI units, columns named with their unit.

    Force scale K W (K the modal stiffness), impulse K W T, energy as
    `plectrum.physical.Scales.energy`.

    Parameters
    ----------
    series : pandas.DataFrame
        A result's ``series`` [ND]: t [T], x [W], v [W/T], y [V], u [W], force [W], impulse
        [W/T], harvested_energy [E], and with a circuit circuit_loss [E] (storage_voltage
        [V]).
    params : Parameters
        The model that ran [ND] (its rho and theta_e convert the energies).
    scales : plectrum.physical.Scales
        The SI scales [ND].

    Returns
    -------
    pandas.DataFrame
        t_s [s], x_mm [mm], v_m_per_s [m/s], voltage_v [V], u_mm [mm], force_n [N],
        power_mw [mW] (the resistor only: V~^2 / R_load), impulse_n_s [N s],
        harvested_energy_uj [µJ], and with a circuit circuit_loss_uj [µJ]
        (storage_voltage_v [V]) [ND].
    """
    import pandas as pd

    K = scales.modal.modal_stiffness_n_per_m
    circuit = {}
    if "circuit_loss" in series:  # a circuit other than the resistor: no load power
        circuit = {"circuit_loss_uj": scales.energy(series["circuit_loss"], params.rho,
                                                    params.theta_e) * 1e6}
        if "storage_voltage" in series:
            circuit["storage_voltage_v"] = series["storage_voltage"] * scales.V
    power = {} if circuit else {"power_mw": scales.power(series["y"]) * 1e3}
    return pd.DataFrame({
        "t_s": series["t"] * scales.T,
        "x_mm": series["x"] * scales.W * 1e3,
        "v_m_per_s": series["v"] * scales.W / scales.T,
        "voltage_v": series["y"] * scales.V,
        "u_mm": series["u"] * scales.W * 1e3,
        "force_n": series["force"] * K * scales.W,
        **power,
        "impulse_n_s": series["impulse"] * K * scales.W * scales.T,
        "harvested_energy_uj": scales.energy(series["harvested_energy"], params.rho,
                                             params.theta_e) * 1e6,
        **circuit,
    })


SI_PLOT_COLUMNS = {"t": ("t_s", "time (s)"), "x": ("x_mm", "tip displacement (mm)"),
                   "u": ("u_mm", "plectrum u (mm)"), "y": ("voltage_v", "voltage (V)"),
                   "power": ("power_mw", "load power (mW)")}


# --- commands -----------------------------------------------------------------------------


def _run(args):
    """single and periodic: validate everything, run once, print, write, plot."""
    from . import physical
    from .presentation import plotting
    from .tables import write_table

    out = check_output("--out", args.out, TABLE_SUFFIXES)
    plot = check_output("--plot", args.plot, PLOT_SUFFIXES)
    device = None
    if args.harvester is not None:
        params, scales, device = _device_params(args)
    else:
        params, scales = _si(args, _params(args))
    circuit = _circuit(args, None if scales is None else physical.circuit_scales(scales))
    solver = {"rtol": args.rtol, "atol": args.atol, "circuit": circuit}
    if device is not None:
        solver["modes"] = _device_modes(args, device, circuit)
    try:
        result = _one_run(args, params, solver, device is not None)
    except ParameterError as exc:
        if device is None:
            raise
        from .design import devices

        exc = devices.design_input(exc, scales)  # the device input behind the field
        if not isinstance(exc, devices.DesignInputError):
            raise exc from None
        raise CliError(_design_option(exc.name, args, exc.reason), str(exc)) from None
    summary = summary_nd = result.summary()
    if scales is not None:
        convert = (physical.single_summary_si if args.command == "single"
                   else physical.periodic_summary_si)
        summary = convert(summary, result.params, scales) | physical.circuit_summary_si(
            summary, result.params, scales)
        if circuit is not None:  # the resistor's load_ohm did not run
            summary.pop("load_ohm")
        if device is not None:
            from .design import devices

            summary |= physical.mode_summary_si(summary_nd, scales)
            summary |= devices.device_summary_si(result, device, scales, args.rpm,
                                                 args.overlap_mm)
    estimate = result.stats.get("mdtm_error_estimate")
    series = result.series if scales is None else si_series(result.series, result.params,
                                                           scales)
    if out is not None:
        extra = {"command": args.command, "units": args.units}
        if scales is not None:
            extra["si_scales"] = {"T_s": scales.T, "W_m": scales.W, "V_v": scales.V,
                                  "load_ohm": scales.load_ohm, "table": args.table}
            if device is not None:
                extra["device"] = {"harvester": str(args.harvester), "rpm": args.rpm,
                                   "overlap_mm": args.overlap_mm}
        if estimate is not None:
            extra["mdtm_error_estimate"] = estimate
        write_table(series, out, params=result.params, method=result.method, extra=extra)
    if plot is not None:
        p = result.params
        if args.command == "single":
            title = f"single pluck, v_p = {result.speed:g}, w_d = {p.w_d:g}, {result.method}"
        else:
            title = (f"periodic, omega = {p.omega:g}, {args.zone} zone, plucked passes "
                     f"{result.plucked_passes}, {result.method}")
        zone_nd = (0.0 if getattr(args, "zone", "rising") == "rising" else -p.w_d, p.w_d)
        if circuit is not None:
            title += f", {circuit.name}"
        if scales is None:
            columns = None if circuit is None else {
                "power": ("harvested_energy", "harvested energy (ND)")}
            fig = plotting.run_figure(series, title, columns, zone=zone_nd)
        else:
            mm = scales.W * 1e3
            columns = dict(SI_PLOT_COLUMNS)
            if circuit is not None:
                columns["power"] = ("harvested_energy_uj", "harvested energy (uJ)")
            fig = plotting.run_figure(series, title, columns,
                                      zone=(zone_nd[0] * mm, zone_nd[1] * mm))
        plotting.save_one(fig, plot)
    _print(summary, args.json)
    return 0


def _device_modes(args, device, circuit):
    """--modes (default: every mode the beam resolves, physical.max_modes) as the model's
    higher modes; a count the beam or the method cannot run names its option."""
    from . import physical
    from .options import MODE_SUPPORT

    h = device.harvester
    n = physical.max_modes(h) if args.modes is None else args.modes
    try:
        modes = physical.dimensionless_modes(h, n, "--modes")
    except ParameterError as exc:
        raise CliError("--modes", str(exc)) from None
    if modes.n_modes > 1:
        given = "--modes" if args.modes is not None else f"--modes (default {n})"
        if getattr(args, "method", "taylor") not in MODE_SUPPORT:
            raise CliError("--method", f"{args.method} solves the one-mode model only; the "
                           f"device runs {given} modes with --method rk or taylor, or give "
                           "--modes 1")
        if circuit is not None:
            raise CliError("--circuit", f"more than one mode ({given}) runs with the "
                           "resistor only; give --modes 1 for the "
                           f"{circuit.name} circuit")
    return modes


def _one_run(args, params, solver, device: bool):
    from .simulate import periodic_pluck, single_pluck

    if args.command == "single":
        speed = params.plucking_speed if device else args.speed
        return single_pluck(params, speed=speed, t_end=args.t_end, n_samples=args.samples,
                            method=args.method, **solver)
    omega = params.omega if device else args.omega
    return periodic_pluck(params, omega=omega, revolutions=args.revolutions, zone=args.zone,
                          t_end=args.t_end, dt_sample=args.dt_sample, method=args.method,
                          **solver)


def _check_grid_choice(args):
    if args.speeds is None and args.overlaps is None and args.omegas is None:
        raise CliError("--speeds/--overlaps/--omegas", "give at least one grid")
    if args.omegas is not None and args.speeds is not None:
        raise CliError("--omegas", "cannot be combined with --speeds (with --overlaps it is "
                       "the pluck map omega x w_d)")


def _check_grids_positive(args):
    import numpy as np

    for opt, grid in (("--speeds", args.speeds), ("--overlaps", args.overlaps),
                      ("--omegas", args.omegas)):
        if grid is not None and not np.all(grid > 0):
            raise CliError(opt, f"values must be > 0 (got {float(np.min(grid)):g})")


def _periodic_grid(args, base, solver, progress):
    """--omegas: one periodic run from rest per omega, one row each."""
    import pandas as pd
    from tqdm import tqdm

    from . import validation
    from .simulate import periodic_pluck

    validation.check_sweep(len(args.omegas), "runs")
    for w in args.omegas:  # everything checked before the first run
        try:
            validation.check_periodic(base.replace(omega=float(w)), args.method,
                                      args.revolutions, args.zone, None, 1e300,
                                      args.rtol, args.atol)
        except ParameterError as exc:
            raise CliError(_option(exc.name, "sweep") if exc.name != "omega"
                           else "--omegas", str(exc)) from None
    rows = []
    for w in tqdm(args.omegas, desc="periodic runs", unit="run", disable=not progress,
                  file=sys.stderr):
        res = periodic_pluck(base, omega=float(w), revolutions=args.revolutions,
                             zone=args.zone, dt_sample=1e300, method=args.method,
                             **solver)
        s = res.summary()
        rows.append({"omega": float(w), "zone": args.zone, "revolutions": s["passes"],
                     "plucked_passes": ",".join(map(str, s["plucked_passes"])),
                     "n_plucked": len(s["plucked_passes"]),
                     "impulse": float(sum(s["impulses"])),
                     "rms_voltage": s["rms_voltage"],
                     "harvested_energy": s["harvested_energy"]})
    return pd.DataFrame(rows), "omega"


def _pluck_map(args, base, solver, progress):
    """--omegas with --overlaps: the pluck map (plectrum.design.pluck_map), omega outer."""
    from . import validation
    from .design import pluck_map

    validation.check_grid(len(args.omegas) * len(args.overlaps), "runs")
    for w in (args.omegas.min(), args.omegas.max()):
        for o in (args.overlaps.min(), args.overlaps.max()):
            try:
                validation.check_periodic(base.replace(omega=float(w), w_d=float(o)),
                                          args.method, args.revolutions, args.zone, None,
                                          1e300, args.rtol, args.atol)
            except ParameterError as exc:
                opt = {"omega": "--omegas", "w_d": "--overlaps"}.get(exc.name)
                raise CliError(opt or _option(exc.name, "sweep") or exc.name, str(exc)
                               ) from None
    table = pluck_map(base, args.omegas, args.overlaps, args.revolutions, args.zone,
                      method=args.method, progress=progress, **solver)
    return table, "omega,w_d"


def _exact_grid(args, base):
    """--method exact: the whole (speed, w_d) grid of single plucks in one parallel kernel."""
    import numpy as np

    from . import validation
    from .kernels import exact

    if base.gamma != 0.0:
        raise CliError("--gamma", "--method exact needs gamma = 0")
    speeds = args.speeds if args.speeds is not None else np.array([base.plucking_speed])
    overlaps = args.overlaps if args.overlaps is not None else np.array([base.w_d])
    validation.check_grid(len(speeds) * len(overlaps), "plucks")
    validation.check_single(base, "exact", args.t_end, 2, args.rtol, args.atol)
    try:
        return exact.sweep(base, speeds, overlaps, t_end=args.t_end), "speed,w_d"
    except ParameterError as exc:  # a grid-wide limit (the closed forms' cancellation)
        raise CliError({"overlaps": "--overlaps", "speeds": "--speeds"}.get(exc.name, exc.name),
                       str(exc)) from None


def _check_plucks(args, base, speeds, overlaps):
    """Every pluck of the grid checked before the first one runs."""
    from . import validation

    for w in overlaps:
        for s in speeds:
            try:
                validation.check_single(base.replace(w_d=float(w)).with_speed(float(s)),
                                        args.method, args.t_end, 2, args.rtol, args.atol)
            except ParameterError as exc:
                grid = {"w_d": "--overlaps", "omega": "--speeds", "speed": "--speeds"}
                raise CliError(grid.get(exc.name) or _option(exc.name, "sweep")
                               or exc.name, str(exc)) from None


def _per_pluck_grid(args, base, solver, progress):
    """--speeds and/or --overlaps with a stepper method: one pluck_sweep per overlap."""
    import pandas as pd
    from tqdm import tqdm

    from . import validation
    from .simulate import pluck_sweep

    overlaps = args.overlaps if args.overlaps is not None else [base.w_d]
    n = (len(args.speeds) if args.speeds is not None else 1) * len(overlaps)
    validation.check_sweep(n, "plucks")
    speeds = args.speeds if args.speeds is not None else [base.plucking_speed]
    _check_plucks(args, base, speeds, overlaps)
    parts = []
    # a 1-D grid shows pluck_sweep's own bar; a 2-D grid one bar over the overlaps instead
    one_d = args.speeds is None or args.overlaps is None
    if args.speeds is None:  # one sweep over the overlaps at the --speed
        grids = [(base, {"overlaps": args.overlaps})]
    else:  # one speed sweep per overlap
        grids = [(base.replace(w_d=float(w)), {"speeds": args.speeds}) for w in overlaps]
    for p, kw in tqdm(grids, desc="overlaps", unit="overlap", file=sys.stderr,
                      disable=one_d or not progress):
        parts.append(pluck_sweep(p, t_end=args.t_end, method=args.method,
                                 progress=progress and one_d, **kw, **solver))
    table = pd.concat(parts, ignore_index=True)
    if args.speeds is not None and args.overlaps is not None:  # speed-major, as --method exact
        n_s, n_w = len(args.speeds), len(overlaps)
        order = [w * n_s + i for i in range(n_s) for w in range(n_w)]
        table = table.iloc[order].reset_index(drop=True)
    axis = ",".join(a for a, g in (("speed", args.speeds), ("w_d", args.overlaps))
                    if g is not None)
    return table, axis


def _emit_sweep(args, table, axis, out, base):
    """The table to --out (with a one-line note), as JSON with --json, else as CSV on stdout."""
    from .tables import write_table

    if out is not None:
        write_table(table, out, params=base, method=args.method, extra={"command": "sweep",
                                                                        "axis": axis})
    if args.json:
        print(json.dumps({"axis": axis, "columns": list(table.columns),
                          "rows": json.loads(table.to_json(orient="values"))}))
    elif out is None:
        sys.stdout.write(table.to_csv(index=False))
    else:
        print(f"{len(table)} rows written to {out}")


def _sweep(args):
    # the checks run in this order so the first bad option reported stays the same
    out = check_output("--out", args.out, TABLE_SUFFIXES)
    _check_grid_choice(args)
    base = _params(args)
    if args.speed is not None:
        base = base.with_speed(args.speed)
    _check_grids_positive(args)
    from . import validation

    circuit = _circuit(args)
    validation.check_circuit(circuit, args.method)
    solver = {"rtol": args.rtol, "atol": args.atol, "circuit": circuit}
    progress = not args.no_progress
    if args.omegas is not None and args.overlaps is not None:
        table, axis = _pluck_map(args, base, solver, progress)
    elif args.omegas is not None:
        table, axis = _periodic_grid(args, base, solver, progress)
    elif args.method == "exact" and circuit is None:  # the resistor's one-kernel grid
        table, axis = _exact_grid(args, base)
    else:
        table, axis = _per_pluck_grid(args, base, solver, progress)
    _emit_sweep(args, table, axis, out, base)
    return 0


def _params_command(args):
    from . import physical

    if args.table is not None:
        _print(physical.parameter_report(args.table, baseline(), args.load), args.json)
        return 0
    device = _device(args.harvester)
    base = baseline(eta=2.0 * device.harvester.damping_ratio, kappa=device.kappa(),
                    R=device.rotor.radius_mm * 1e-3 / physical.DEFAULT_LENGTH_SCALE)
    load = args.load if args.load is not None else (
        device.load_kohm * 1e3 if device.load_kohm is not None else None)
    report = physical.parameter_report(device.harvester, base, load)
    report["table"] = device.harvester.name
    report["plectra"] = device.rotor.plectra
    report["volume_cm3"] = device.volume_cm3
    _print(report, args.json)
    return 0


def _device(source):
    from .design import devices
    from .physical import HarvesterFileError

    try:
        return devices.load_device(source)
    except HarvesterFileError as exc:
        raise CliError("--harvester", str(exc)) from None


def _design(args):
    import numpy as np

    from .design import devices
    from .design.maps import band_offsets
    from .tables import write_table

    out = check_output("--out", args.out, TABLE_SUFFIXES)
    plot = check_output("--plot", args.plot, PLOT_SUFFIXES)
    device = _device(args.harvester)
    for opt, grid in (("--rpm", args.rpm), ("--overlap-mm", args.overlap_mm)):
        if not np.all(grid > 0):
            raise CliError(opt, f"values must be > 0 (got {float(np.min(grid)):g})")
    if args.speed_band:
        try:
            band_offsets(args.speed_band, args.band_points)
        except ParameterError as exc:
            raise CliError("--speed-band" if exc.name == "speed_band" else "--band-points",
                           str(exc)) from None
    from . import validation

    validation.check_grid(len(args.rpm) * len(args.overlap_mm) * (
        args.band_points if args.speed_band else 1), "cells")
    from .physical import circuit_scales

    # every cell is checked before the first one runs (devices.si_design_map); a refusal
    # names the option the user gave, or the device file's key
    try:
        _, scales = devices.device_model(device, float(args.rpm[0]),
                                         float(args.overlap_mm[0]), args.load_kohm,
                                         args.plectra)
        circuit = _circuit(args, circuit_scales(scales))
        modes = _device_modes(args, device, circuit)
        df = devices.si_design_map(device, args.rpm, args.overlap_mm, args.load_kohm,
                                   args.plectra, args.revolutions, args.zone,
                                   speed_band=args.speed_band, band_points=args.band_points,
                                   check=args.check, progress=not args.no_progress,
                                   circuit=circuit, modes=modes)
    except devices.DesignInputError as exc:
        raise CliError(_design_option(exc.name, args, exc.reason), str(exc)) from None
    if circuit is not None:
        summary_circuit = {"circuit": circuit.name}
    else:
        summary_circuit = {}
    key = "band_mean_power_mw" if args.speed_band else "mean_power_mw"
    feasible = df[df["feasible"]]
    summary = {"harvester": device.harvester.name, **summary_circuit, "modes": modes.n_modes,
               "cells": len(df), "feasible": int(df["feasible"].sum()),
               "fragile": int(df["fragile"].sum())}
    if args.check:  # with a band: every band point converged
        conv = df["band_converged" if args.speed_band else "converged"].astype(bool)
        summary["unconverged"] = int((~conv).sum())
        feasible = feasible[conv[feasible.index]]
    if len(feasible):
        best = feasible.loc[feasible[key].idxmax()]
        summary.update({"best_rpm": float(best["rpm"]), "best_overlap_mm":
                        float(best["overlap_mm"]), f"best_{key}": float(best[key]),
                        "best_pattern": str(best["pattern"]),
                        "best_fragile": bool(best["fragile"])})
    else:
        summary["best_rpm"] = None
    if out is not None:
        write_table(df, out, extra={"command": "design", "harvester": str(args.harvester),
                                    "speed_band": args.speed_band})
    if plot is not None:
        from .presentation import design_plots, plotting

        plotting.save_one(design_plots.si_map(df, device.harvester.name, key, FRAGILE_MARGIN),
                          plot)
    _print(summary, args.json)
    return 0


def _design_option(name: str, args, reason: str = "") -> str:
    """The option of `plectrum design` behind a design input (`devices.DESIGN_INPUTS`): the
    grid's own options, --load-kohm and --plectra where the user gave them, else the device
    file (the message names its key)."""
    given = {"rpm": "--rpm", "overlap_mm": "--overlap-mm", "revolutions": "--revolutions",
             "load_kohm": "--load-kohm" if args.load_kohm is not None else None,
             "plectra": "--plectra" if args.plectra is not None else None}
    if name == "plectra" and given["plectra"] is None and reason.startswith(ZONES_OVERLAP):
        return "--overlap-mm"  # the file's plectra leave no room for this overlap
    if name == "plectra" and given["plectra"] is None:
        return "--plectra"  # e.g. a method of one plectrum: --plectra 1 runs it
    return given.get(name) or f"--harvester ({args.harvester}: {name})"


def _one_line(message) -> str:
    return " ".join(str(message).split())


def _option(name: str, command: str):
    if command == "single" and name == "omega":  # single sets omega = speed / R
        return "--speed"
    return OPTION_OF.get(name)


def _explain(exc: ParameterError, command: str) -> str:
    option = _option(exc.name, command)
    return f"{option}: {exc}" if option else str(exc)


def _explain_failure(exc, command: str) -> str:
    """A SimulationError names its parameter as 'name=value: ...'; lead with the option."""
    text = str(exc)
    option = _option(text.split("=", 1)[0], command) if "=" in text else None
    return f"{option}: simulation failed: {text}" if option else f"simulation failed: {text}"


def main(argv=None) -> int:
    """Run the ``plectrum`` command.

    Bad input, a failed simulation or any other error prints one line on stderr (leading
    with the option that explains it), never a traceback; warnings print one line each.

    Parameters
    ----------
    argv : list of str, optional
        The arguments after the program name [ND]; default ``sys.argv[1:]``.

    Returns
    -------
    int
        The exit status [ND]: 0 on success, 2 after an error.

    Raises
    ------
    SystemExit
        From the parser: status 2 for a usage error (one line), 0 for ``--help`` and
        ``--version``.
    """
    args = build_parser().parse_args(argv)
    from .simulate import SimulationError

    def one_line_warning(message, category, filename, lineno, file=None, line=None):
        print(f"plectrum: warning: {_one_line(message)}", file=sys.stderr)

    with warnings.catch_warnings():
        warnings.simplefilter("default")
        warnings.showwarning = one_line_warning
        try:
            if args.command == "params":
                return _params_command(args)
            if args.command == "design":
                return _design(args)
            if args.command == "sweep":
                return _sweep(args)
            return _run(args)
        except CliError as exc:
            message = str(exc)
        except ParameterError as exc:
            message = _explain(exc, args.command)
        except SimulationError as exc:
            message = _explain_failure(exc, args.command)
        except OSError as exc:  # writing --out or --plot
            message = f"{getattr(exc, 'filename', None) or 'output'}: {exc.strerror or exc}"
        except Exception as exc:  # never a traceback; say what broke, in one line
            message = f"internal error ({type(exc).__name__}): {exc}"
    print(f"plectrum: error: {_one_line(message)}", file=sys.stderr)
    return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
