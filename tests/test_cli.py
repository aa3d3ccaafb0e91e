"""The plectrum command: every option documented with its default, the new commands and
options (issue 12), and every bad invocation one line on stderr, exit 2, before compute
(issue 15). Most calls run main() in-process; a few go through a real subprocess to show
there is no traceback."""

import json
import os
import re
import subprocess
import sys

import pandas as pd
import pytest

from plectrum import cli
from plectrum.tables import read_table


def run(capsys, *args):
    code = cli.main([str(a) for a in args])
    out = capsys.readouterr()
    return code, out.out, out.err


def _exit_code(fn):
    try:
        return fn()
    except SystemExit as exc:  # argparse errors and --help/--version
        return exc.code


# --- bad invocations: one line, exit 2, the parameter named, nothing computed ---------------

BAD = [
    # (arguments, text the single stderr line must contain)
    (["single"], "--speed"),
    (["single", "--speed", "abc"], "--speed"),
    (["single", "--speed", "nan"], "--speed"),
    (["single", "--speed", "inf"], "--speed"),
    (["single", "--speed", "-3"], "speed"),
    (["single", "--speed", "0"], "speed"),
    (["single", "--speed", "24", "--overlap", "400"], "--overlap"),
    (["single", "--speed", "24", "--overlap", "0"], "--overlap"),
    (["single", "--speed", "24", "--radius", "-1"], "--radius"),
    (["single", "--speed", "24", "--eta", "-1"], "--eta"),
    (["single", "--speed", "24", "--kappa", "0"], "--kappa"),
    (["single", "--speed", "24", "--rho", "-4"], "--rho"),
    (["single", "--speed", "24", "--theta-e", "0"], "--theta-e"),
    (["single", "--speed", "24", "--gamma", "nan"], "--gamma"),
    (["single", "--speed", "24", "--t-end", "0"], "--t-end"),
    (["single", "--speed", "24", "--t-end", "1e300"], "--t-end"),
    (["single", "--speed", "24", "--t-end", "0.01"], "--t-end"),
    (["single", "--speed", "24", "--samples", "1"], "--samples"),
    (["single", "--speed", "24", "--samples", "1000000000"], "--samples"),
    (["single", "--speed", "24", "--samples", "2.5"], "--samples"),
    (["single", "--speed", "24", "--rtol", "0.5"], "--rtol"),
    (["single", "--speed", "24", "--rtol", "1e300"], "--rtol"),
    (["single", "--speed", "24", "--rtol", "1e-20"], "--rtol"),
    (["single", "--speed", "24", "--atol", "1"], "--atol"),
    (["single", "--speed", "24", "--method", "euler"], "--method"),
    (["single", "--speed", "0.01", "--method", "mdtm"], "--speed"),
    (["single", "--speed", "0.1", "--method", "mdtm"], "--speed"),
    (["single", "--speed", "0.2", "--method", "mdtm"], "--speed"),
    (["single", "--speed", "24", "--gamma", "-0.1", "--method", "mdtm"], "--gamma"),
    (["single", "--speed", "24", "--gamma", "-0.5"], "--gamma"),  # escapes over the barrier
    (["single", "--speed", "24", "--gamma", "-0.5", "--method", "taylor"], "--gamma"),
    (["single", "--speed", "24", "--kappa", "1e300"], "--kappa"),  # too stiff to integrate
    (["single", "--speed", "24", "--rho", "1e300"], "--rho"),
    (["single", "--speed", "24", "--gamma", "1e300", "--method", "mdtm"], "--gamma"),
    (["single", "--speed", "24", "--kappa", "1e12", "--method", "mdtm"], "--kappa"),
    (["single", "--speed", "24", "--units", "si"], "--table"),
    (["single", "--speed", "24", "--table", "1"], "--units"),
    (["single", "--speed", "24", "--load", "100"], "--units"),
    (["single", "--speed", "24", "--units", "si", "--table", "1", "--rho", "3"], "--rho"),
    (["single", "--speed", "24", "--units", "si", "--table", "7"], "--table"),
    (["single", "--speed", "24", "--units", "kelvin"], "--units"),
    (["single", "--speed", "24", "--units", "si", "--table", "1", "--load", "-5"], "--load"),
    (["single", "--speed", "24", "--phase", "1"], "--phase"),  # single starts at u = 0
    (["single", "--speed", "24", "--bogus"], "--bogus"),
    (["periodic"], "--omega"),
    (["periodic", "--omega", "0"], "omega"),
    (["periodic", "--omega", "1e-9"], "--omega"),
    (["periodic", "--omega", "0.05", "--revolutions", "0"], "--revolutions"),
    (["periodic", "--omega", "0.05", "--revolutions", "-3"], "--revolutions"),
    (["periodic", "--omega", "0.05", "--revolutions", "1000000000"], "--revolutions"),
    (["periodic", "--omega", "0.05", "--revolutions", "1e9"], "--revolutions"),
    (["periodic", "--omega", "0.05", "--zone", "sideways"], "--zone"),
    (["periodic", "--omega", "0.05", "--phase", "nan"], "--phase"),
    (["periodic", "--omega", "0.05", "--phase", "1e300"], "--phase"),  # below float resolution
    # the closed forms' cancellation limit (w_d >= v_p / sqrt(3000 kappa))
    (["single", "--speed", "24", "--overlap", "1e-6", "--method", "exact"], "--overlap"),
    (["sweep", "--speeds", "24", "--overlaps", "1e-6", "--method", "exact"], "--overlaps"),
    (["periodic", "--omega", "0.05", "--dt-sample", "0"], "--dt-sample"),
    (["periodic", "--omega", "0.05", "--dt-sample", "1e-9"], "--dt-sample"),
    (["periodic", "--omega", "0.05", "--t-end", "1e300"], "--t-end"),
    (["periodic", "--omega", "0.0005", "--method", "mdtm"], "--omega"),
    (["periodic", "--omega", "0.05", "--rtol", "0.5"], "--rtol"),
    (["sweep"], "--speeds"),
    (["sweep", "--speeds", "1:2"], "--speeds"),
    (["sweep", "--speeds", "a:b:3"], "--speeds"),
    (["sweep", "--speeds", "1:2:0"], "--speeds"),
    (["sweep", "--speeds", "0,1"], "--speeds"),
    (["sweep", "--speeds", ","], "--speeds"),
    (["sweep", "--speeds", "1:3:1000000"], "--speeds"),
    (["sweep", "--omegas", "0.1", "--speeds", "3"], "--omegas"),
    (["sweep", "--omegas", "1e-9"], "--omega"),
    (["sweep", "--omegas", "0.1", "--method", "linear"], "--method"),  # not a method
    (["sweep", "--speeds", "10,20", "--method", "exact", "--gamma", "0.1"], "--gamma"),
    (["sweep", "--speeds", "0.01,20", "--method", "mdtm"], "--speed"),
    (["sweep", "--overlaps", "1,400"], "--overlap"),
    (["params"], "--table"),
    (["params", "--table", "2"], "--table"),
    (["params", "--table", "1", "--load", "0"], "--load"),
    (["frobnicate"], "frobnicate"),
    ([], "COMMAND"),
]


def _bad_out(tmp_path):
    (tmp_path / "afile.csv").write_text("x\n")
    (tmp_path / "adir").mkdir()
    return [
        (["--out", str(tmp_path / "adir")], "--out"),  # a directory
        (["--out", str(tmp_path / "x.txt")], "--out"),  # unknown extension
        (["--out", ""], "--out"),  # empty name
        (["--out", "   "], "--out"),
        (["--out", str(tmp_path / "missing" / "x.csv")], "--out"),  # missing directory
        (["--out", str(tmp_path / "afile.csv" / "x.csv")], "--out"),  # a path under a file
        (["--out", "/proc/x.parquet"], "--out"),  # a directory nothing can be written into
        (["--plot", str(tmp_path / "x.svg")], "--plot"),
        (["--plot", str(tmp_path / "missing" / "x.png")], "--plot"),
        (["--plot", str(tmp_path / "adir")], "--plot"),
    ]


def _assert_one_line(code, err, needle):
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("plectrum: error: ")
    assert needle in lines[0], lines[0]
    assert "Traceback" not in err


@pytest.fixture
def no_compute(monkeypatch):
    """The drivers must not be reached for input refused by the CLI's own checks."""
    from plectrum import simulate

    def boom(*_a, **_k):
        raise AssertionError("computed before refusing")

    monkeypatch.setattr(simulate.engine, "run", boom)


@pytest.mark.parametrize(("args", "needle"), BAD, ids=[" ".join(a) or "(none)" for a, _ in BAD])
def test_bad_invocation_is_one_line_exit_2(capsys, args, needle):
    code = _exit_code(lambda: cli.main(args))
    _assert_one_line(code, capsys.readouterr().err, needle)


def test_bad_output_paths_are_refused_before_compute(capsys, tmp_path, no_compute):
    cases = _bad_out(tmp_path)
    for command in (["single", "--speed", "24"], ["periodic", "--omega", "0.05"]):
        for extra, needle in cases:
            code = _exit_code(lambda c=command, e=extra: cli.main([*c, *e]))
            _assert_one_line(code, capsys.readouterr().err, needle)
    for extra, needle in cases[:7]:
        code = _exit_code(lambda e=extra: cli.main(["sweep", "--speeds", "10,20", *e]))
        _assert_one_line(code, capsys.readouterr().err, needle)
    assert not (tmp_path / "missing").exists()  # no directory created silently


def test_count_of_bad_invocations():
    assert len(BAD) + 2 * 10 + 7 >= 50


def test_sizes_are_refused_before_compute(capsys, no_compute, monkeypatch):
    from plectrum import simulate

    monkeypatch.setattr(simulate, "zone_passes", lambda *a, **k: (_ for _ in ()).throw(
        AssertionError("computed before refusing")))
    for args, needle in ((["periodic", "--omega", "0.05", "--revolutions", "1000000000"],
                          "--revolutions"),
                         (["periodic", "--omega", "1e-9"], "--omega"),
                         (["single", "--speed", "24", "--t-end", "1e300"], "--t-end")):
        _assert_one_line(_exit_code(lambda a=args: cli.main(a)), capsys.readouterr().err,
                         needle)


@pytest.mark.parametrize("args", [
    ["single", "--speed", "24", "--rtol", "0.5"],
    ["periodic", "--omega", "0.05", "--revolutions", "1000000000"],
    ["single", "--speed", "24", "--gamma", "-0.5"],
    ["single", "--speed", "24", "--out", "/nonexistent-dir/x.csv"],
])
def test_subprocess_shows_no_traceback(args):
    out = subprocess.run([sys.executable, "-m", "plectrum.cli", *args], capture_output=True,
                         text=True, timeout=300)
    _assert_one_line(out.returncode, out.stderr, "--")
    assert out.stdout == ""


# --- help, defaults, version -------------------------------------------------------------


def _subparsers():
    parser = cli.build_parser()
    action = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    return parser, action.choices


def test_every_option_has_help_and_a_default_or_is_required():
    _, subs = _subparsers()
    for name, sub in subs.items():
        for action in sub._actions:
            if not action.option_strings or action.dest == "help":
                continue
            assert action.help, f"{name} {action.option_strings} has no help"
            if action.required or action.nargs == 0:  # required options and flags
                continue
            assert "default" in action.help, f"{name} {action.option_strings}: no default"


def test_help_cites_no_file_and_no_markup(capsys):
    parser, subs = _subparsers()
    texts = [parser.format_help(), *(s.format_help() for s in subs.values())]
    for text in texts:
        assert "DESIGN" not in text and ".md" not in text and "``" not in text
        assert ":func:" not in text and ":mod:" not in text
    helps = {name: sub.format_help() for name, sub in subs.items()}
    for option in ("--method", "--revolutions", "--zone"):
        assert re.search(rf"{option} \S+ +\S", helps["periodic"].replace("\n", " "))
    assert "--table" in helps["params"] and "Table A1" in helps["params"]


def test_version(capsys):
    from importlib.metadata import version

    assert _exit_code(lambda: cli.main(["--version"])) == 0
    out = capsys.readouterr().out.strip()
    assert out.startswith(f"plectrum {version('plectrum')} (python ")
    for pkg in ("numpy", "scipy", "numba", "llvmlite"):  # the numerics behind every result
        assert f"{pkg} {version(pkg)}" in out


def test_choices_come_from_the_library():
    from plectrum.kernels.contact import ZONES
    from plectrum.simulate import METHODS

    _, subs = _subparsers()
    opts = {a.dest: a for a in subs["periodic"]._actions}
    assert tuple(opts["method"].choices) == METHODS and tuple(opts["zone"].choices) == ZONES


# --- the new options do what they say ----------------------------------------------------


def test_model_parameters_reach_the_run(capsys):
    code, out, _ = run(capsys, "single", "--speed", 24, "--t-end", 20, "--eta", 0.02,
                       "--kappa", 200, "--rho", 3, "--theta-e", 0.05, "--json")
    assert code == 0
    import plectrum

    ref = plectrum.single_pluck(plectrum.baseline(eta=0.02, kappa=200, rho=3, theta_e=0.05),
                                24.0, t_end=20.0)
    assert json.loads(out)["impulse"] == pytest.approx(ref.impulse, rel=1e-12)


def test_periodic_phase_and_csv_out(capsys, tmp_path):
    path = tmp_path / "run.csv"
    code, out, _ = run(capsys, "periodic", "--omega", 0.05, "--revolutions", 3, "--phase",
                       "1e6", "--out", path, "--json")
    assert code == 0 and json.loads(out)["revolutions"] == 3
    df, meta = read_table(path)
    assert list(df.columns)[:3] == ["t", "x", "v"] and meta["command"] == "periodic"


def test_units_si_writes_unit_suffixed_columns(capsys, tmp_path):
    path = tmp_path / "si.parquet"
    code, out, _ = run(capsys, "single", "--speed", 24, "--t-end", 20, "--samples", 201,
                       "--units", "si", "--table", 1, "--out", path, "--json")
    assert code == 0
    summary = json.loads(out)
    df, meta = read_table(path)
    assert list(df.columns) == ["t_s", "x_mm", "v_m_per_s", "voltage_v", "u_mm", "force_n",
                                "power_mw", "impulse_n_s", "harvested_energy_uj"]
    assert df["harvested_energy_uj"].iloc[-1] == pytest.approx(summary["harvested_energy_uj"],
                                                               rel=1e-9)
    T = meta["si_scales"]["T_s"]
    assert df["t_s"].iloc[-1] == pytest.approx(20 * T)


@pytest.mark.parametrize(("command", "suffix"), [
    (["single", "--speed", "24", "--t-end", "20"], ".png"),
    (["periodic", "--omega", "0.17", "--revolutions", "2"], ".pdf"),
])
def test_plot_writes_the_figure(capsys, tmp_path, command, suffix):
    path = tmp_path / f"run{suffix}"
    code, _, err = run(capsys, *command, "--plot", path)
    assert code == 0, err
    head = path.read_bytes()[:8]
    assert head.startswith(b"\x89PNG" if suffix == ".png" else b"%PDF")


def test_sweep_speeds_csv_with_progress_on_stderr(capsys, tmp_path):
    path = tmp_path / "s.csv"
    code, out, err = run(capsys, "sweep", "--speeds", "10:40:4", "--t-end", 50, "--out", path)
    assert code == 0
    df, meta = read_table(path)
    assert df["speed"].tolist() == [10.0, 20.0, 30.0, 40.0] and meta["axis"] == "speed"
    assert "plucks" in err and "100%" in err  # the tqdm bar
    assert "4 rows" in out


def test_sweep_grid_rk_and_exact_agree_with_recontacts(capsys, tmp_path):
    """v_p = 0.5 is caught six times: the exact grid kernel follows every episode."""
    a, b = tmp_path / "rk.parquet", tmp_path / "lin.csv"
    common = ["sweep", "--speeds", "0.5,30", "--overlaps", "1,3", "--t-end", 50,
              "--no-progress"]
    assert run(capsys, *common, "--out", a)[0] == 0
    assert run(capsys, *common, "--method", "exact", "--out", b)[0] == 0
    rk, lin = read_table(a)[0], read_table(b)[0]
    merged = rk.merge(lin, on=["speed", "w_d"], suffixes=("_rk", "_lin"))
    assert len(merged) == 4
    pd.testing.assert_series_equal(merged["impulse_rk"], merged["impulse_lin"],
                                   check_names=False, rtol=1e-7)


def test_sweep_omegas_json(capsys):
    code, out, _ = run(capsys, "sweep", "--omegas", "0.05,0.17", "--revolutions", 5, "--json",
                       "--no-progress")
    assert code == 0
    data = json.loads(out)
    rows = [dict(zip(data["columns"], r, strict=True)) for r in data["rows"]]
    assert [r["plucked_passes"] for r in rows] == ["1,3,5", "1"]


def test_mdtm_warning_is_one_line(capsys):
    code, _, err = run(capsys, "single", "--speed", 24, "--gamma", 0.1, "--method", "mdtm",
                       "--t-end", 50)
    assert code == 0
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("plectrum: warning: mdtm at gamma = 0.1")


def test_cli_keeps_the_design_contract(capsys, tmp_path):
    import math

    code, out, _ = run(capsys, "single", "--speed", 24, "--t-end", 50, "--json")
    data = json.loads(out)
    assert set(data) == {"separation_time", "contact_end", "impulse", "release_displacement",
                         "release_velocity", "max_contact_force", "rms_voltage", "rms_window",
                         "harvested_energy"}
    assert data["contact_end"] == "geometric"
    assert data["separation_time"] == pytest.approx(math.asin(0.01) / 0.08, abs=1e-12)
    path = tmp_path / "series.parquet"
    code, out, _ = run(capsys, "periodic", "--omega", 0.17, "--revolutions", 3, "--json",
                       "--out", path)
    data = json.loads(out)
    assert data["passes"] == 3 and len(data["impulses"]) == len(data["plucked_passes"])
    df, meta = read_table(path)
    assert list(df.columns) == ["t", "x", "v", "y", "u", "force", "power", "impulse",
                                "harvested_energy"]
    assert meta["params"]["omega"] == 0.17 and meta["method"] == "rk"
    code, out, _ = run(capsys, "periodic", "--omega", 0.17, "--revolutions", 3, "--zone",
                       "rising", "--phase", 0, "--overlap", 3, "--radius", 300, "--gamma", 0,
                       "--json")
    # plucked_revolutions and revolutions: the former names, kept for one release
    assert set(json.loads(out)) == {"plucked_passes", "impulses", "rms_voltage",
                                    "harvested_energy", "passes", "plucked_revolutions",
                                    "revolutions"}


def test_unwritable_directory_is_refused(capsys, tmp_path):
    if os.geteuid() == 0:
        pytest.skip("root writes anywhere; /proc stands in for an unwritable directory above")
    d = tmp_path / "ro"
    d.mkdir()
    d.chmod(0o500)
    try:
        code, _, err = run(capsys, "single", "--speed", 24, "--out", d / "x.csv")
        _assert_one_line(code, err, "not writable")
    finally:
        d.chmod(0o700)
