"""The interface circuits (plectrum.circuits, plectrum.kernels.circuit) against independent
oracles: a scipy solve_ivp run per phase (tests/circuit_oracle.py), the energy balance, the
limits of the battery and the storage capacitor, and the classical results for a sinusoidal
motion (the bridge's optimum at half the open-circuit voltage, SECE 4x that optimum).

Tolerances. The oracle runs DOP853 at rtol 1e-12, plectrum rk and taylor at rtol 1e-12 (exact:
closed forms, at gamma = 0 where every circuit phase is linear): event
times agree to 1e-9 max(1, t) (measured <= 1e-9 over 60-220 events; an event time's error is
the guard's error over its rate, and a guard crossing at a slow rate amplifies it), energies to
1e-8 relative (measured <= 2e-11). The energy balance holds to 1e-8 relative to the plectrum's
work (measured ~1e-10): every circuit energy is either a quadrature or a closed form.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from circuit_oracle import HARV, LOSS, YS, circuit_run
from oracle import passes

import plectrum
from plectrum import circuits as C
from plectrum.batch import periodic_batch
from plectrum.kernels.contact import geometric_separation_time
from plectrum.parameters import ParameterError

BASE = plectrum.baseline(gamma=0.01)
METHODS = ["rk", "taylor", "exact"]


def _base(method, p=BASE):
    """The case for ``method``: exact solves gamma = 0 (every circuit phase linear), the
    event loop the Duffing beam of gamma = 0.01."""
    return p.replace(gamma=0.0) if method == "exact" else p
TOL = {"rtol": 1e-12, "atol": 1e-14}
CIRCUITS = [C.Battery(0.05, 0.005), C.Storage(10.0, 0.5), C.Storage(5.0, 0.2, 0.02, 0.003),
            C.SECE(0.9), C.SSHI(0.8, 0.05, 0.002)]
IDS = ["battery", "storage-empty", "storage", "sece", "sshi"]


def _oracle_params(p):
    return {k: getattr(p, k) for k in ("eta", "gamma", "kappa", "R", "omega", "phi0",
                                       "theta_e")}


def _compare(res, oracle, t_scale):
    ev = res.circuit_events
    names = [e[0] for e in oracle["events"]]
    assert list(ev["event"]) == names
    t_or = np.array([e[1] for e in oracle["events"]])
    assert np.all(np.abs(ev["t"].to_numpy() - t_or) <= 1e-9 * np.maximum(1.0, t_or))
    s = oracle["state"]
    assert res.harvested_energy == pytest.approx(s[HARV], rel=1e-8)
    assert res.circuit_loss == pytest.approx(s[LOSS], rel=1e-8, abs=1e-8 * t_scale)
    if res.circuit.name == "storage":
        assert res.electrical_state["storage_voltage"] == pytest.approx(s[YS], rel=1e-8)


@pytest.mark.parametrize("circuit", CIRCUITS, ids=IDS)
@pytest.mark.parametrize("method", METHODS)
def test_single_pluck_matches_scipy_oracle(circuit, method):
    t_end = 150.0
    base = _base(method)
    oracle = circuit_run(_oracle_params(base.replace(phi0=0.0)), circuit.as_dict(),
                         [(0.0, geometric_separation_time(base))], t_end)
    res = plectrum.single_pluck(base, method=method, circuit=circuit, t_end=t_end,
                                n_samples=2, **TOL)
    assert len(res.circuit_events) > 40
    _compare(res, oracle, abs(oracle["state"][HARV]))
    got = [(e.contact_start, e.separation_time) for e in res.episodes.itertuples()]
    want = [(a, b) for a, b, _ in oracle["episodes"]]
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-9 * t_end)


@pytest.mark.parametrize("circuit", [CIRCUITS[0], CIRCUITS[2], CIRCUITS[4]],
                         ids=["battery", "storage", "sshi"])
@pytest.mark.parametrize("method", ["taylor", "exact"])
def test_periodic_plucks_match_scipy_oracle(circuit, method):
    # speeds at which every circuit plucks in at least two of the three passes
    p = _base(method, BASE.replace(omega=0.06 if method != "exact" else 0.05, phi0=1.0))
    res = plectrum.periodic_pluck(p, revolutions=3, zone="symmetric", method=method,
                                  circuit=circuit, dt_sample=1.0, **TOL)
    t_end = res.stats["t_end"]
    zones = passes(p.R, p.omega, p.phi0, p.w_d, "symmetric", 3)
    oracle = circuit_run(_oracle_params(p), circuit.as_dict(), zones, t_end)
    _compare(res, oracle, abs(oracle["state"][HARV]))
    got = [(e.contact_start, e.separation_time) for e in res.episodes.itertuples()]
    np.testing.assert_allclose(got, [(a, b) for a, b, _ in oracle["episodes"]], rtol=0,
                               atol=1e-9 * t_end)
    assert len(got) >= 2


@pytest.mark.parametrize("circuit", [C.Resistor(4.78), *CIRCUITS], ids=["resistor", *IDS])
@pytest.mark.parametrize("method", METHODS)
def test_energy_balance(circuit, method):
    """E(t) + c_s y_s^2 / (2 theta_e) + damping + harvested + circuit loss = E(0) + work."""
    p = _base(method)
    res = plectrum.single_pluck(p, method=method, circuit=circuit, t_end=300.0, n_samples=2,
                                **TOL)
    x, v, y, _, work, damping, _ = res.trajectory.final_state
    stored = 0.5 * v * v + 0.5 * x * x + 0.25 * p.gamma * x**4 + y * y / (2 * p.theta_e)
    initial = 0.0
    if circuit.name == "storage":
        initial = circuit.capacitance_ratio * circuit.voltage0**2 / (2 * p.theta_e)
    total = stored + res.electrical_state.get("stored_energy", 0.0) + damping + \
        res.harvested_energy + res.circuit_loss
    assert total == pytest.approx(initial + work, rel=1e-8)


def test_resistor_is_the_paper_model_bit_for_bit():
    """The default circuit and an explicit Resistor(rho) give identical arrays; a Resistor's
    rho is the run's rho."""
    for method in ("rk", "taylor"):
        a = plectrum.single_pluck(BASE, method=method, n_samples=201)
        b = plectrum.single_pluck(BASE, method=method, n_samples=201,
                                  circuit=C.Resistor(BASE.rho))
        np.testing.assert_array_equal(a.trajectory.samples, b.trajectory.samples)
        np.testing.assert_array_equal(a.trajectory.events, b.trajectory.events)
        assert list(a.series.columns) == ["t", "x", "v", "y", "u", "force", "power", "impulse",
                                          "harvested_energy"]
        assert "circuit" not in a.summary() and a.circuit_loss == 0.0
    c = plectrum.single_pluck(BASE, n_samples=2, method="taylor", circuit=C.Resistor(2.0))
    d = plectrum.single_pluck(BASE.replace(rho=2.0), n_samples=2, method="taylor")
    assert c.params.rho == 2.0 and c.harvested_energy == d.harvested_energy


@pytest.mark.parametrize("method", ["taylor", "exact"])
def test_battery_at_vanishing_voltage_is_a_short_circuit(method):
    """y_b -> 0 (ideal diodes): y stays at +-y_b, so the sink gets y_b times the total
    variation of x, the motion of the short-circuited beam."""
    yb = 1e-7
    res = plectrum.single_pluck(_base(method), method=method, circuit=C.Battery(yb),
                                t_end=100.0, n_samples=200_001, **TOL)
    x = res.series["x"].to_numpy()
    variation = np.abs(np.diff(x)).sum()  # sampled at dt 5e-4: low by O(dt^2) at extrema
    assert res.harvested_energy / yb == pytest.approx(variation, rel=1e-6)
    assert np.max(np.abs(res.series["y"])) <= yb * (1 + 1e-9)


@pytest.mark.parametrize("method", ["taylor", "exact"])
def test_storage_with_a_huge_capacitor_is_a_battery(method):
    """c_s -> infinity at y_s(0) = y_b, no load: the capacitor's energy gain tends to the
    battery's harvest, the difference O(1/c_s) (the capacitor's voltage rises by
    Delta = H theta_e / (c_s y_b) over the run)."""
    yb, yd = 0.05, 0.004
    base = _base(method)
    bat = plectrum.single_pluck(base, method=method, circuit=C.Battery(yb, yd), t_end=150.0,
                                n_samples=2, **TOL)
    gaps = []
    for cs in (1e6, 1e7):
        sto = plectrum.single_pluck(base, method=method, t_end=150.0, n_samples=2, **TOL,
                                    circuit=C.Storage(cs, 0.0, voltage0=yb, diode_drop=yd))
        gain = sto.electrical_state["stored_energy"] - cs * yb**2 / (2 * BASE.theta_e)
        gaps.append(gain / bat.harvested_energy - 1.0)
        assert sto.circuit_loss == pytest.approx(bat.circuit_loss, rel=1e-3)
        assert sto.harvested_energy == 0.0
        assert len(sto.circuit_events) == len(bat.circuit_events)
    assert gaps[1] < 1e-4 and gaps[0] / gaps[1] == pytest.approx(10.0, rel=0.05)


def _per_cycle(circuit, p, method, cycles=10):
    """Harvested energy per cycle of the free ringing after a pluck, and its amplitude."""
    period = 2 * math.pi
    t1 = 100.0
    res = plectrum.single_pluck(p, method=method, circuit=circuit,
                                t_end=t1 + cycles * period + 1.0, n_samples=40_001, **TOL)
    s = res.series
    h = np.interp([t1, t1 + cycles * period], s["t"], s["harvested_energy"])
    window = (s["t"] >= t1) & (s["t"] <= t1 + cycles * period)
    return (h[1] - h[0]) / cycles, float(np.abs(s["x"][window]).max())


@pytest.mark.parametrize("method", ["taylor", "exact"])
def test_sinusoidal_motion_classical_results(method):
    """Weak coupling (theta_e = 1e-5, no damping): the free ringing is x = X sin t. The bridge
    harvests 4 y_b (X - y_b / theta_e) per cycle, a parabola in y_b peaking at half the
    open-circuit amplitude theta_e X, and SECE harvests 4 theta_e X^2, four times the
    bridge's optimum (ideal diodes)."""
    p = plectrum.baseline(eta=0.0, theta_e=1e-5)
    sece, amp = _per_cycle(C.SECE(), p, method)
    v_oc = p.theta_e * amp
    ratios = np.linspace(0.2, 0.8, 7)
    runs = [_per_cycle(C.Battery(r * v_oc), p, method) for r in ratios]
    energy = np.array([e for e, _ in runs])
    own = np.array([a for _, a in runs])  # each run's own amplitude
    np.testing.assert_allclose(energy, 4 * ratios * v_oc * (own - ratios * amp), rtol=1e-3)
    a, b, _ = np.polyfit(ratios, energy, 2)
    assert -b / (2 * a) == pytest.approx(0.5, abs=2e-3)
    best = _per_cycle(C.Battery(0.5 * v_oc), p, method)[0]
    assert sece / best == pytest.approx(4.0, rel=2e-3)


def test_batch_cells_with_a_circuit_equal_periodic_runs():
    omegas = np.array([0.05, 0.08])
    circuit = C.SSHI(0.7, 0.06, 0.001)
    out = periodic_batch(BASE, omegas, 3.0, revolutions=4, circuit=circuit, rtol=1e-10)
    assert list(out["method"]) == ["taylor", "taylor"] and out["ok"].all()
    for i, om in enumerate(omegas):
        ref = plectrum.periodic_pluck(BASE, omega=om, revolutions=4, method="taylor",
                                      circuit=circuit, rtol=1e-10, atol=1e-12,
                                      dt_sample=1e3)
        assert out["harvested_energy"][i] == pytest.approx(ref.harvested_energy, rel=1e-12)
        np.testing.assert_allclose(out["passes"]["pass_harvested_energy"][i],
                                   ref.passes["pass_harvested_energy"], rtol=1e-10)
    gamma0 = periodic_batch(BASE.replace(gamma=0.0), omegas, 3.0, revolutions=2,
                            circuit=circuit)
    assert list(gamma0["method"]) == ["exact", "exact"]  # auto: the closed form at gamma = 0


def test_results_report_the_circuit():
    circuit = C.Storage(4.0, 0.3)
    res = plectrum.periodic_pluck(BASE, omega=0.05, revolutions=2, method="taylor",
                                  circuit=circuit)
    summary = res.summary()
    assert summary["circuit"] == {"circuit": "storage", "capacitance_ratio": 4.0, "load": 0.3,
                                  "voltage0": 0.0, "diode_drop": 0.0}
    assert summary["rms_voltage"] is None
    for key in ("circuit_loss", "storage_voltage", "stored_energy", "circuit_phase", "y"):
        assert key in summary
    assert set(res.circuit_events["event"]) <= {"conduction_start", "conduction_end"}
    assert {"circuit_loss", "storage_voltage"} <= set(res.series.columns)
    assert "power" not in res.series.columns
    last = res.series.iloc[-1]
    assert last["harvested_energy"] == pytest.approx(res.harvested_energy, rel=1e-12)
    assert last["storage_voltage"] == pytest.approx(summary["storage_voltage"], rel=1e-12)
    ev = res.trajectory.event_table
    assert (np.diff(ev["harvested_energy"]) >= -1e-12).all()  # cumulative, circuit included


BAD = [
    (lambda: C.Battery(0.0), "Battery.voltage"),
    (lambda: C.Battery(-1.0), "Battery.voltage"),
    (lambda: C.Battery(0.1, -0.01), "Battery.diode_drop"),
    (lambda: C.SSHI(1.0, 0.1), "SSHI.inversion"),
    (lambda: C.SSHI(-0.1, 0.1), "SSHI.inversion"),
    (lambda: C.SSHI(0.5, 0.0), "SSHI.voltage"),
    (lambda: C.Storage(0.0, 1.0), "Storage.capacitance_ratio"),
    (lambda: C.Storage(1.0, -1.0), "Storage.load"),
    (lambda: C.Storage(1.0, 1.0, voltage0=-0.1), "Storage.voltage0"),
    (lambda: C.Storage(1.0, 1.0, diode_drop=-0.1), "Storage.diode_drop"),
    (lambda: C.SECE(0.0), "SECE.efficiency"),
    (lambda: C.SECE(1.5), "SECE.efficiency"),
    (lambda: C.Battery("0.1"), "Battery.voltage"),
    (lambda: C.Battery(math.nan), "Battery.voltage"),
    (lambda: C.Resistor(0.0), "Resistor.rho"),
    (lambda: C.make_circuit("diode"), "circuit"),
    (lambda: C.make_circuit("battery", volts=1.0), "Battery.volts"),
    (lambda: C.make_circuit("battery"), "Battery.voltage"),
    (lambda: plectrum.single_pluck(BASE, method="mdtm", circuit=C.SECE()), "method"),
    (lambda: plectrum.single_pluck(BASE, method="exact", circuit=C.SECE()), "gamma"),
    (lambda: plectrum.periodic_pluck(BASE, method="mdtm", circuit=C.Battery(0.1)), "method"),
    (lambda: periodic_batch(BASE, [0.1], 3.0, method="exact", circuit=C.Battery(0.1)),
     "gamma"),
    (lambda: plectrum.single_pluck(BASE, circuit="battery"), "circuit"),
]


def test_bad_circuits_are_refused_naming_the_field():
    for make, field in BAD:
        with pytest.raises(ParameterError) as err:
            make()
        assert err.value.name == field, (field, str(err.value))
        assert "\n" not in str(err.value)


def test_si_mapping_round_trips():
    scales = {"voltage": 12.5, "capacitance": 20e-9, "omega_n": 1200.0}
    c = C.from_si("storage", scales, capacitance_ratio=10e-6, load=1e5, voltage0=1.0,
                  diode_drop=0.3)
    assert c.capacitance_ratio == pytest.approx(500.0)
    assert c.load == pytest.approx(1 / (1e5 * 20e-9 * 1200.0))
    assert c.voltage0 == pytest.approx(0.08) and c.diode_drop == pytest.approx(0.024)
    back = C.to_si(c, scales)
    assert back["capacitance_F"] == pytest.approx(10e-6)
    assert back["load_ohm"] == pytest.approx(1e5)
    s = C.from_si("sshi", scales, inversion=5.0, voltage=3.0)
    assert s.inversion == pytest.approx(math.exp(-math.pi / 10.0))
    with pytest.raises(ParameterError, match="SSHI.inversion"):
        C.from_si("sshi", scales, inversion=-1.0, voltage=3.0)
    with pytest.raises(ParameterError) as err:  # the value as the user gave it, in V
        C.from_si("battery", scales, voltage=-5.0)
    assert err.value.name == "Battery.voltage" and err.value.value == "-5.0 V"
    assert C.from_si("storage", scales, capacitance_ratio=1e-6, load=math.inf).load == 0.0


def test_circuit_outputs_use_the_vocabulary():
    from plectrum.vocabulary import ALIASES, VOCABULARY

    for circuit in (C.Storage(4.0, 0.3), C.SSHI(0.5, 0.1)):
        res = plectrum.periodic_pluck(BASE, omega=0.1, revolutions=2, method="taylor",
                                      circuit=circuit)
        names = [*res.series.columns, *res.trajectory.event_table.columns,
                 *res.summary(), *res.circuit_events.columns]
        unknown = sorted({n for n in names if n not in VOCABULARY and n not in ALIASES})
        assert not unknown, unknown


@pytest.mark.parametrize(("method", "runs"), [("taylor", "taylor"), ("auto", "exact")])
def test_circuit_map_cells_sample_x_in_the_batch_kernel(method, runs):
    """A design map with a circuit stays in the batch kernel with max_displacement: its
    sampled cells (taylor, or at gamma = 0 with auto the circuit's closed form) equal
    periodic_pluck's run and max |x| (the same samples, the same parabola refinement) to
    round-off."""
    from plectrum.design import max_abs_displacement, simulate_cells
    from plectrum.kernels.columns import EV_X, S_X

    base = BASE.replace(gamma=0.0)
    circuit = C.SSHI(0.7, 0.3)
    cells = {"omega": np.array([0.05, 0.12]), "w_d": np.array([2.0, 3.5])}
    sim = simulate_cells(base, cells, 4, method=method, circuit=circuit, dt_sample=0.1)
    assert (sim["exact"] == (runs == "exact")).all()
    for i in range(2):
        ref = plectrum.periodic_pluck(base.replace(omega=cells["omega"][i], w_d=cells["w_d"][i]),
                                      revolutions=4, method=runs, circuit=circuit,
                                      dt_sample=0.1, rtol=1e-10, atol=1e-12)
        t = ref.trajectory
        want = max_abs_displacement(t.t, t.samples[:, S_X], t.events[:, EV_X])
        assert sim["max_displacement"][i] == pytest.approx(want, rel=1e-12)
        assert sim["harvested_energy"][i] == pytest.approx(ref.harvested_energy, rel=1e-12)
