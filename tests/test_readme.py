"""Every number of the README's findings and examples is recomputed here (exact method,
gamma = 0, a few seconds), so the README cannot drift from the library. The circuit finding
is checked by tests/test_circuit_study.py, the landing page's shape by tests/test_docs.py.
Each quoted value is compared at the digits the README prints."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

import plectrum

README = (Path(__file__).resolve().parents[1] / "README.md").read_text()
TEXT = " ".join(README.split())  # line breaks as spaces
BASE = plectrum.baseline()


def _numbers(s):
    return [float(v) for v in re.findall(r"-?\d+(?:\.\d+)?", s)]


def _decimals(s):
    return len(s.split(".")[1]) if "." in s else 0


@pytest.mark.parametrize("figure,axis", [("Fig. 4", "v_p"), ("Fig. 6", "w_d")])
def test_rms_voltages(figure, axis):
    m = re.search(r"([\d., ]+) at " + axis + r" = ([\d., ]+?) \(" + figure, TEXT)
    assert m, figure
    quoted = [v.strip() for v in m.group(1).split(",") if v.strip()]
    points = _numbers(m.group(2))
    t_end = float(re.search(r"RMS voltages\*\* over 0 ≤ τ ≤ (\d+)", TEXT).group(1))
    assert len(quoted) == len(points) == 3
    for q, x in zip(quoted, points, strict=True):
        p, speed = (BASE, x) if axis == "v_p" else (BASE.replace(w_d=x), BASE.plucking_speed)
        rms = plectrum.single_pluck(p, speed, method="exact", t_end=t_end, n_samples=2)
        assert f"{rms.rms_voltage:.{_decimals(q)}f}" == q, (figure, x)


def test_critical_speed_and_overlap():
    m = re.search(r"With w_d = ([\d.]+) contact is lost \(at τ ≈ ([\d.]+)\) for v_p ≲ (\d+); "
                  r"the impulse peaks at v_p ≈ (\d+)\. At v_p = (\d+) the critical overlap is "
                  r"w_d ≈ ([\d.]+)", TEXT)
    assert m
    w_d, tau, v_lost, v_peak, v_base, w_crit = m.groups()
    speeds = np.linspace(5.0, 60.0, 551)
    sw = plectrum.exact_sweep(BASE, speeds, [float(w_d)])
    lost = sw[sw["contact_end"] == "loss"]
    assert math.ceil(lost["speed"].max()) == int(v_lost)
    assert {f"{t:.3f}" for t in lost["separation_time"]} == {tau}
    assert round(sw["speed"][sw["impulse"].idxmax()]) == int(v_peak)
    ov = plectrum.exact_sweep(BASE, [float(v_base)], np.linspace(0.5, 7.9, 741))
    assert f"{ov[ov['contact_end'] == 'loss']['w_d'].min():.1f}" == w_crit
    assert f"{ov[ov['contact_end'] != 'loss']['w_d'].max():.1f}" == w_crit


def test_contact_zone_pass_patterns():
    """rising: omega = 0.05 misses the 2nd pass, 0.17 plucks once then misses four;
    symmetric: 0.05 plucks every pass, 0.17 passes 1 and 5 (five passes each)."""
    assert "ω = 0.05 misses the 2nd pass (Fig. 7b) and ω = 0.17 plucks once then misses " \
           "four passes" in TEXT
    assert "Under `symmetric` (eq. 25) ω = 0.05 plucks every pass and ω = 0.17 plucks " \
           "passes 1 and 5" in TEXT

    def plucked(zone, omega):
        return plectrum.periodic_pluck(BASE, omega=omega, revolutions=5, zone=zone,
                                       method="exact").plucked_passes

    assert plucked("rising", 0.05) == [1, 3, 5]
    assert plucked("rising", 0.17) == [1]
    assert plucked("symmetric", 0.05) == [1, 2, 3, 4, 5]
    assert plucked("symmetric", 0.17) == [1, 5]
    assert "per.plucked_passes                                 # [1, 3, 5]" in README


def test_contact_poles():
    m = re.search(r"poles −([\d.]+) ± ([\d.]+)i, −([\d.]+), ±iω in contact", TEXT)
    assert m
    A = np.array([[0, 1, 0], [-1 - BASE.kappa, -BASE.eta, 1], [0, -BASE.theta_e, -BASE.rho]])
    ev = np.linalg.eigvals(A)
    pair = ev[np.argmax(ev.imag)]
    real = ev[np.argmin(np.abs(ev.imag))].real
    re_s, im_s, real_s = m.groups()
    assert f"{-pair.real:.{_decimals(re_s)}f}" == re_s
    assert f"{pair.imag:.{_decimals(im_s)}f}" == im_s
    assert f"{-real:.{_decimals(real_s)}f}" == real_s


def test_python_example_values():
    m = re.search(r"res\.separation_time, res\.contact_end, res\.impulse +# ([\d.]+)\.\.\., "
                  r"'(\w+)', ([\d.]+)\.\.\.", README)
    assert m
    r = plectrum.single_pluck(BASE, speed=24.0, method="exact", n_samples=2)
    assert f"{r.separation_time:.{_decimals(m.group(1))}f}".startswith(m.group(1))
    assert r.contact_end == m.group(2)
    assert str(r.impulse).startswith(m.group(3))


def test_readme_speed_is_the_published_bench_run():
    """The README's speed paragraph is what benchmarks/publish.py writes from the published
    `make bench` run (docs/bench/targets.csv, machine.txt): no hand-copied ratio."""
    import importlib.util

    root = Path(__file__).resolve().parents[1]
    spec = importlib.util.spec_from_file_location("bench_hook", root / "docs/hooks/bench.py")
    hook = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(hook)
    text = (root / "README.md").read_text()
    a, b = text.index(hook.README_START), text.index(hook.README_END) + len(hook.README_END)
    assert text[a:b] == hook.readme_speed()
    assert "–" not in hook.readme_speed()  # every ratio the paragraph names is in the run


def test_more_than_one_mode_finding():
    """The modes bullet: one pluck of the PZT-5H bimorph with one and nine modes (taylor,
    tau to 200 as `snakemake modes`' convergence table), at the digits printed."""
    from plectrum import design, physical

    m = re.search(r"at (\d+) rpm and ([\d.]+) mm overlap harvests ([\d.]+) µJ with one mode "
                  r"and ([\d.]+) µJ with the nine modes its beam resolves: one mode predicts "
                  r"([\d.]+) times the energy. The peak contact force is ([\d.]+) N with one "
                  r"mode and ([\d.]+) N with nine", TEXT)
    assert m
    rpm, ov = float(m.group(1)), float(m.group(2))
    dev = design.load_device(physical.HARVESTER_DIR / "pzt5h_bimorph.yaml")
    conv = design.mode_convergence(dev, rpm, ov, 200.0)
    assert int(conv["modes"].iloc[-1]) == 9
    one, nine = conv.iloc[0], conv.iloc[-1]
    for quoted, value in ((m.group(3), one["energy_uj"]), (m.group(4), nine["energy_uj"]),
                          (m.group(5), one["energy_uj"] / nine["energy_uj"]),
                          (m.group(6), one["max_contact_force_n"]),
                          (m.group(7), nine["max_contact_force_n"])):
        assert float(quoted) == pytest.approx(value, abs=0.51 * 10 ** -_decimals(quoted))
