"""The N-mode model (plectrum.modes): rk and taylor against an independent scipy oracle written
in modal coordinates, the energy balance with every mode's damping, N = 1 bit for bit the
paper's model, and the refusals (methods and circuits of one mode only, bad mode data)."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import plectrum as pl
from plectrum import ParameterError, circuits
from plectrum.modes import Modes, check_mode_count, mode_energies
from plectrum.parameters import baseline

# three made-up higher modes with the signs a cantilever's have (tip, coupling alternate)
MODES = Modes(omega=(6.3, 17.5, 34.4), eta=(0.092, 0.255, 0.50), tip=(-0.8, 0.6, -0.45),
              coupling=(1.5, -0.7, 0.4), curvature=(-4.0, 9.0, -16.0))
T_END = 60.0


def _oracle(p, modes, t_end, rtol=1e-12, atol=1e-14):
    """solve_ivp in modal coordinates (q_i, q_i', y, load energy), contact by terminal
    events on delta = u - sum phi_i q_i, from rest at u = 0 rising; nothing from plectrum's
    numerics. Returns (episodes [(start, end)], final modal state)."""
    n = modes.n_modes
    om = np.array((1.0, *modes.omega))
    eta = np.array((p.eta, *modes.eta))
    phi = np.array((1.0, *modes.tip))
    a = np.array((1.0, *modes.coupling))
    t_geo = math.asin(p.w_d / p.R) / p.omega

    def u(t):
        return p.R * math.sin(p.omega * t)

    def rhs(t, s, contact):
        q, dq, y = s[:n], s[n:2 * n], s[2 * n]
        f = p.kappa * (u(t) - phi @ q) if contact else 0.0
        ddq = -eta * dq - om**2 * q + a * y + phi * f
        ddq[0] -= p.gamma * q[0] ** 3
        return np.concatenate([dq, ddq, [-p.rho * y - p.theta_e * (a @ dq),
                                         p.rho / p.theta_e * y * y]])

    def delta(t, s, contact):
        return u(t) - phi @ s[:n]

    s, t, contact, start, episodes = np.zeros(2 * n + 2), 0.0, True, 0.0, []
    while t < t_geo:
        delta.terminal, delta.direction = True, (-1.0 if contact else 1.0)
        sol = solve_ivp(rhs, (t, t_geo), s, method="DOP853", rtol=rtol, atol=atol,
                        args=(contact,), events=delta)
        if sol.t_events[0].size:
            t, s = float(sol.t_events[0][0]), sol.y_events[0][0]
            if contact:
                episodes.append((start, t))
            else:
                start = t
            contact = not contact
        else:
            t, s = t_geo, sol.y[:, -1]
    if contact:
        episodes.append((start, t_geo))
    sol = solve_ivp(rhs, (t_geo, t_end), s, method="DOP853", rtol=rtol, atol=atol,
                    args=(False,))
    return episodes, sol.y[:, -1]


def _energy(fs, modes, p):
    """Stored energy of a final state (tip state, then the higher modes' columns)."""
    e = mode_energies(fs[0], fs[1], fs[7:], modes, p.gamma).sum()
    return float(e + fs[2] ** 2 / (2.0 * p.theta_e))


@pytest.mark.parametrize("gamma", [0.0, 0.02])
@pytest.mark.parametrize("method", ["rk", "taylor"])
def test_n_modes_against_scipy_in_modal_coordinates(method, gamma):
    """Separation time, harvested energy and every mode's final state against scipy's DOP853
    at rtol 1e-12 (our runs at rtol 1e-11). The energy is an integral of y^2 over ~10
    periods of mode 1: errors of ~1e-10 in the event time and the state; 1e-7 relative (3
    orders above both solvers' accumulated error, 6 below a wrong mode's effect)."""
    p = baseline(gamma=gamma)
    r = pl.single_pluck(p, speed=1.0, method=method, t_end=T_END, n_samples=11, modes=MODES,
                        rtol=1e-11, atol=1e-13)
    episodes, ref = _oracle(r.params, MODES, T_END)
    assert len(r.episodes) == len(episodes)
    assert r.separation_time == pytest.approx(episodes[-1][1], rel=1e-8)
    n = MODES.n_modes
    assert r.harvested_energy == pytest.approx(ref[2 * n + 1], rel=1e-7)
    fs = r.trajectory.final_state
    q1 = fs[0] - np.dot(MODES.tip, fs[7::2])
    scale = np.max(np.abs(ref[:2 * n + 1]))
    got = np.concatenate([[q1], fs[7::2], [fs[1] - np.dot(MODES.tip, fs[8::2])], fs[8::2],
                          [fs[2]]])
    np.testing.assert_allclose(got, ref[:2 * n + 1], rtol=0, atol=1e-7 * scale)


@pytest.mark.parametrize("method", ["rk", "taylor"])
def test_n_modes_energy_balance(method):
    """E(t_end) - E(0) = W - D - Q with D summing every mode's eta_i q_i'^2: to 1e-9 of the
    work (each quadrature is integrated to rtol 1e-11 with the state)."""
    p = baseline(gamma=0.01)
    r = pl.single_pluck(p, speed=2.0, method=method, t_end=T_END, n_samples=11, modes=MODES,
                        rtol=1e-11, atol=1e-13)
    fs = r.trajectory.final_state
    work, diss, load = fs[4], fs[5], fs[6]
    assert diss > 0.0 and load > 0.0
    assert _energy(fs, MODES, r.params) - (work - diss - load) == pytest.approx(
        0.0, abs=1e-9 * abs(work))


@pytest.mark.parametrize("method", ["rk", "taylor"])
def test_rk_and_taylor_agree_with_modes(method):
    """The two steppers on one periodic run with four modes: harvested energy to 1e-7."""
    p = baseline(omega=0.05)
    runs = {m: pl.periodic_pluck(p, revolutions=2, method=m, modes=MODES, rtol=1e-11,
                                 atol=1e-13) for m in ("rk", "taylor")}
    assert runs[method].harvested_energy == pytest.approx(runs["rk"].harvested_energy,
                                                          rel=1e-7)


@pytest.mark.parametrize("method", ["rk", "taylor"])
def test_one_mode_is_the_papers_model_bit_for_bit(method):
    p = baseline(gamma=0.01)
    a = pl.single_pluck(p, speed=1.0, method=method, t_end=100.0, n_samples=501)
    b = pl.single_pluck(p, speed=1.0, method=method, t_end=100.0, n_samples=501,
                        modes=Modes())
    np.testing.assert_array_equal(a.trajectory.samples, b.trajectory.samples)
    np.testing.assert_array_equal(a.trajectory.final_state, b.trajectory.final_state)


def test_higher_modes_add_series_columns():
    r = pl.single_pluck(baseline(), speed=1.0, t_end=T_END, n_samples=101, modes=MODES)
    s = r.series
    for i in range(1, MODES.n_modes + 1):
        assert f"q{i}" in s and f"dq{i}" in s
    # the tip is the modes' sum, the clamp curvature their curvature-weighted sum
    tip = s["q1"] + sum(MODES.tip[i] * s[f"q{i + 2}"] for i in range(3))
    np.testing.assert_allclose(tip, s["x"], rtol=0, atol=1e-12 * np.max(np.abs(s["x"])))
    curv = s["q1"] + sum(MODES.curvature[i] * s[f"q{i + 2}"] for i in range(3))
    np.testing.assert_allclose(s["clamp_curvature"], curv, rtol=1e-12, atol=1e-12)


def test_refusals_name_modes():
    p = baseline()
    for method in ("mdtm", "exact"):
        with pytest.raises(ParameterError, match="one-mode model") as e:
            pl.single_pluck(p, speed=1.0, method=method, modes=MODES)
        assert e.value.name == "modes"
    with pytest.raises(ParameterError, match="resistor only") as e:
        pl.single_pluck(p, speed=1.0, circuit=circuits.SSHI(0.8, 0.5), modes=MODES)
    assert e.value.name == "modes"
    with pytest.raises(ParameterError) as e:
        pl.periodic_pluck(p, revolutions=1, method="mdtm", modes=MODES)
    assert e.value.name == "modes"
    with pytest.raises(ParameterError) as e:
        pl.single_pluck(p, speed=1.0, modes=3)
    assert e.value.name == "modes"
    fast = Modes(omega=(1e5,), eta=(0.0,), tip=(1.0,), coupling=(1.0,), curvature=(1.0,))
    with pytest.raises(ParameterError, match="too stiff") as e:  # 1e5 x t_end 500 > 1e7
        pl.single_pluck(p, speed=1.0, t_end=500.0, modes=fast)
    assert e.value.name == "modes"
    bad = [({"omega": (0.5,)}, "modes.omega"), ({"omega": (3.0, 2.0)}, "modes.omega"),
           ({"eta": (-0.1,)}, "modes.eta"), ({"tip": (math.nan,)}, "modes.tip"),
           ({"coupling": (1.0, 2.0)}, "modes")]
    for change, name in bad:
        fields = {"omega": (6.0,), "eta": (0.1,), "tip": (-0.8,), "coupling": (1.0,),
                  "curvature": (-3.0,)} | change
        if name == "modes.omega" and len(change["omega"]) == 2:
            fields = {k: v * 2 if k != "omega" else v for k, v in fields.items()}
        with pytest.raises(ParameterError) as e:
            Modes(**fields)
        assert e.value.name == name, change
    for n in (0, -1, 1.5, True, "2", math.inf, math.nan):
        with pytest.raises(ParameterError) as e:
            check_mode_count(n, 9, "--modes")
        assert e.value.name == "--modes"
    with pytest.raises(ParameterError, match="at most 9"):
        check_mode_count(10, 9)
    assert check_mode_count(3.0, 9) == 3


def test_dimensionless_modes_of_a_uniform_bimorph():
    """The PZT-5H bimorph is piezo over its whole length (one section): the uniform
    clamped-free beam's frequency ratios, a tip value of the same magnitude for every
    mass-normalised mode (|psi_i(L)| = 2 / sqrt(m L)), and N = 1 the paper's model."""
    from plectrum import physical

    h = physical.harvester(physical.HARVESTER_DIR / "pzt5h_bimorph.yaml")
    assert physical.dimensionless_modes(h, 1).n_modes == 1
    m = physical.dimensionless_modes(h, 4)
    np.testing.assert_allclose(m.omega, [6.267, 17.547, 34.39], rtol=2e-4)
    np.testing.assert_allclose(np.abs(m.tip), 1.0, rtol=1e-8)
    assert all(e == pytest.approx(2.0 * h.damping_ratio * w, rel=1e-12)
               for e, w in zip(m.eta, m.omega, strict=True))
    n_max = physical.max_modes(h)
    with pytest.raises(ParameterError, match="at most") as e:
        physical.dimensionless_modes(h, n_max + 1, "--modes")
    assert e.value.name == "--modes"


def test_modal_model_counts_the_tip_mass():
    """K = omega^2 M with M including the tip mass equals int EI phi''^2 (the frequency
    equation has the mass; a modal mass without it breaks K by M_t / M)."""
    from dataclasses import replace

    from plectrum import physical

    h = replace(physical.harvester("1"), tip_mass=2e-3)
    mm = physical.modal_model(h)
    assert mm.modal_stiffness_n_per_m == pytest.approx(mm.stiffness_from_curvature_n_per_m,
                                                       rel=1e-6)


@pytest.mark.parametrize("method", ["rk", "taylor"])
@pytest.mark.parametrize("modes", [Modes(), MODES], ids=["one", "four"])
def test_the_clamp_curvature_peak_is_tracked_on_the_dense_output(method, modes):
    """The event loop's peak of |sum c_i q_i| against the largest of 200 001 samples of the
    same run (spacing 3e-4, 1/60 of mode 4's period: the sampled peak is low by at most
    ~(pi/60)^2/2 = 1.4e-3 relative): never below the samples, within 2e-3 of them."""
    r = pl.single_pluck(baseline(), speed=2.0, method=method, t_end=T_END, n_samples=200_001,
                        modes=modes, rtol=1e-11, atol=1e-13)
    sampled = float(np.max(np.abs(r.series["clamp_curvature"])))
    peak = r.summary()["max_clamp_curvature"]
    assert sampled * (1.0 - 1e-12) <= peak <= sampled * (1.0 + 2e-3)


def test_batch_cells_with_modes_are_the_periodic_runs():
    """periodic_cells(modes=...) runs taylor cells in the batch kernel: each cell's energy
    and clamp-curvature peak as periodic_pluck(..., method="taylor", modes=...) (the same
    kernel on the same arrays: to 1e-12); exact refuses more than one mode."""
    b = baseline()
    omega = np.array([0.05, 0.1])
    out = pl.periodic_cells(b, {"omega": omega}, revolutions=3, modes=MODES)
    assert list(out["method"]) == ["taylor", "taylor"]
    for i, w in enumerate(omega):
        r = pl.periodic_pluck(b.replace(omega=w), revolutions=3, method="taylor", modes=MODES)
        assert out["harvested_energy"][i] == pytest.approx(r.harvested_energy, rel=1e-12)
        assert out["max_clamp_curvature"][i] == pytest.approx(
            r.summary()["max_clamp_curvature"], rel=1e-12)
    with pytest.raises(ParameterError) as e:
        pl.periodic_cells(b, {"omega": omega}, revolutions=3, method="exact", modes=MODES)
    assert e.value.name == "modes"
    one = pl.periodic_cells(b, {"omega": omega}, revolutions=3, modes=Modes())
    np.testing.assert_array_equal(one["max_clamp_curvature"], one["max_displacement"])


def test_a_device_map_checks_the_strain_of_every_mode():
    """The design map with modes: peak_strain from the cells' clamp-curvature peak; with one
    mode bit for bit the map without modes."""
    from plectrum import physical
    from plectrum.design import devices

    dev = devices.load_device(physical.HARVESTER_DIR / "pzt5h_bimorph.yaml")
    h = dev.harvester
    grid = ([300.0, 900.0], [0.3])
    plain = devices.si_design_map(dev, *grid, revolutions=4, progress=False)
    one = devices.si_design_map(dev, *grid, revolutions=4, progress=False, modes=Modes())
    np.testing.assert_array_equal(plain["peak_strain"], one["peak_strain"])
    four = devices.si_design_map(dev, *grid, revolutions=4, progress=False,
                                 modes=physical.dimensionless_modes(h, 4))
    params, sc = devices.device_model(dev, 300.0, 0.3)
    strain = (four["max_clamp_curvature"] * sc.W * physical.clamp_strain_per_tip(h))
    np.testing.assert_allclose(four["peak_strain"], strain, rtol=1e-12)
    assert not np.allclose(four["mean_power_mw"], plain["mean_power_mw"], rtol=1e-3)


def test_a_sweep_takes_modes():
    """pluck_sweep(modes=...): each row the single pluck with those modes."""
    p = baseline()
    df = pl.pluck_sweep(p, speeds=[1.0, 2.0], t_end=T_END, method="taylor", modes=MODES)
    for speed, energy, curv in zip(df["speed"], df["harvested_energy"],
                                   df["max_clamp_curvature"], strict=True):
        r = pl.single_pluck(p, speed, t_end=T_END, n_samples=2, method="taylor", modes=MODES)
        assert energy == r.harvested_energy and curv == r.summary()["max_clamp_curvature"]
    assert "max_clamp_curvature" not in pl.pluck_sweep(p, speeds=[1.0], t_end=T_END)
    with pytest.raises(ParameterError) as e:
        pl.pluck_sweep(p, speeds=[1.0], method="exact", modes=MODES)
    assert e.value.name == "modes"
