"""The batch periodic API against single periodic runs, and the exact method's re-contacts."""

import numpy as np
import pytest

import plectrum
from plectrum.batch import periodic_batch
from plectrum.kernels.model import I_WORK


@pytest.mark.parametrize("zone", ["rising", "symmetric"])
def test_exact_batch_equals_periodic_pluck(zone):
    """Same kernels, same pass times: per-pass rows equal periodic_pluck's to round-off (the
    batch kernel is compiled without sampling, so LLVM may contract a product differently)."""
    base = plectrum.baseline()
    omegas = [0.01, 0.05, 0.17]
    batch = periodic_batch(base, omegas, 3.0, 5, zone=zone)
    assert batch["ok"].all()
    for i, om in enumerate(omegas):
        run = plectrum.periodic_pluck(base, om, 5, zone=zone, method="exact")
        rev = run.passes
        np.testing.assert_array_equal(batch["passes"]["plucked"][i], rev["plucked"].to_numpy())
        np.testing.assert_allclose(batch["passes"]["impulse"][i], rev["impulse"].to_numpy(),
                                   rtol=1e-14)
        np.testing.assert_allclose(batch["passes"]["max_contact_force"][i],
                                   rev["max_contact_force"].to_numpy(), rtol=1e-14)
        np.testing.assert_allclose(batch["passes"]["pass_harvested_energy"][i],
                                   rev["pass_harvested_energy"].to_numpy(), rtol=1e-13,
                                   atol=1e-13)
        np.testing.assert_allclose(batch["plectrum_work"][i], rev["plectrum_work"].sum()
                                   + run.trajectory.final_state[I_WORK]
                                   - rev["beam_work"].sum(), rtol=1e-13)
        assert batch["harvested_energy"][i] == pytest.approx(run.harvested_energy, rel=1e-14)
        assert batch["t_end"][i] == run.stats["t_end"]
        # max |x| by closed-form search >= every sample, and within the sampling error of a
        # unit-frequency oscillation sampled every dt: 1 - cos(dt/2) <= dt^2/8
        x = np.abs(run.series["x"].to_numpy())
        dt = run.series["t"].iloc[1] - run.series["t"].iloc[0]
        assert x.max() <= batch["max_displacement"][i] <= x.max() * (1 + 1.5 * dt**2 / 8)


def test_batch_is_independent_of_cell_order_and_count():
    base = plectrum.baseline()
    om = np.array([0.02, 0.05, 0.11, 0.17])
    wd = np.array([1.0, 3.0, 5.0, 2.0])
    all_cells = periodic_batch(base, om, wd, 6)
    for i in range(4):
        one = periodic_batch(base, om[i:i + 1], wd[i:i + 1], 6)
        for key, arr in one.items():
            if key == "passes":
                for name, a in arr.items():
                    np.testing.assert_array_equal(a[0], all_cells["passes"][name][i])
            else:
                np.testing.assert_array_equal(arr[0], all_cells[key][i])


def test_taylor_batch_matches_periodic_pluck():
    base = plectrum.baseline(gamma=0.01)
    batch = periodic_batch(base, [0.05, 0.17], 3.0, 5)
    for i, om in enumerate([0.05, 0.17]):
        run = plectrum.periodic_pluck(base, om, 5, method="taylor")
        np.testing.assert_array_equal(batch["passes"]["plucked"][i], run.passes["plucked"])
        np.testing.assert_allclose(batch["passes"]["impulse"][i], run.passes["impulse"],
                                   rtol=1e-12, atol=1e-12)
        assert np.isnan(batch["max_displacement"][i])


def test_six_episode_recontact_through_all_four_methods():
    """v_p = 0.5: the plectrum catches the beam six times in one pass; every method agrees."""
    base = plectrum.baseline()
    runs = {m: plectrum.single_pluck(base, 0.5, t_end=10.0, method=m, rtol=1e-12, atol=1e-14)
            for m in ("rk", "taylor", "mdtm", "exact")}
    ref = runs["rk"].episodes
    assert len(ref) == 6
    for m, r in runs.items():
        assert len(r.episodes) == 6, m
        for col in ("contact_start", "separation_time"):
            np.testing.assert_allclose(r.episodes[col], ref[col], atol=5e-9, err_msg=m)
        # mdtm chains six Pade closed forms: 1e-6 relative, as in the periodic oracle cases
        np.testing.assert_allclose(r.episodes["impulse"], ref["impulse"], rtol=1e-6, err_msg=m)


def test_exact_method_refuses_nonlinear_stiffness():
    with pytest.raises(plectrum.ParameterError, match="gamma"):
        plectrum.single_pluck(plectrum.baseline(gamma=0.01), 24.0, method="exact")


@pytest.mark.parametrize(("speed", "w_d"), [(0.01, 3.0), (0.1, 3.0), (24.0, 299.9)])
def test_slow_chatter_is_followed_by_every_method(speed, w_d):
    """A slow pluck chatters: the beam is lost and caught again within a fraction of a step
    or scan cell (58-74 episodes). The slope test finds every re-contact in the Taylor loop
    and in the exact closed form alike (rk, with its short steps, is the reference)."""
    base = plectrum.baseline(w_d=w_d)
    t_end = 3000.0 if speed < 0.05 else 500.0
    kw = {"t_end": t_end, "n_samples": 2, "rtol": 1e-12, "atol": 1e-14}
    ref = plectrum.single_pluck(base, speed, method="rk", **kw)
    assert len(ref.episodes) > 20
    for m in ("taylor", "exact"):
        r = plectrum.single_pluck(base, speed, method=m, **kw)
        assert len(r.episodes) == len(ref.episodes), m
        assert r.separation_time == pytest.approx(ref.separation_time, abs=1e-8), m
        # grazing episodes make the totals sensitive: 1e-4 relative
        assert r.impulse == pytest.approx(ref.impulse, rel=1e-4), m
        assert r.harvested_energy == pytest.approx(ref.harvested_energy, rel=1e-4), m


def test_cells_vary_any_field_and_mix_methods():
    """Cells may vary any parameter; gamma = 0 cells run exact, the others taylor."""
    from plectrum.batch import periodic_cells

    base = plectrum.baseline()
    cells = {"omega": [0.05, 0.05, 0.12], "rho": [1.0, 4.78, 2.0], "gamma": [0.0, 0.01, 0.0],
             "kappa": [316.23, 100.0, 316.23]}
    out = periodic_cells(base, cells, revolutions=4)
    assert list(out["method"]) == ["exact", "taylor", "exact"]
    for i in range(3):
        p = base.replace(**{k: v[i] for k, v in cells.items()})
        run = plectrum.periodic_pluck(p, revolutions=4, method=out["method"][i])
        np.testing.assert_array_equal(out["passes"]["plucked"][i], run.passes["plucked"])
        np.testing.assert_allclose(out["passes"]["impulse"][i], run.passes["impulse"], rtol=1e-12)
        assert out["harvested_energy"][i] == pytest.approx(run.harvested_energy, rel=1e-12)
    with pytest.raises(plectrum.ParameterError, match="w_d"):
        periodic_cells(base, {"w_d": [1.0, 400.0]})



def test_a_forked_child_runs_cells_on_a_pool_of_its_own(monkeypatch):
    """workspace.over_cells keeps a thread pool per process: a child forked after the parent
    made one (multiprocessing's default start on Linux) inherits the pool object without its
    threads, so it must make and use its own."""
    import multiprocessing as mp

    from plectrum.kernels import workspace

    monkeypatch.setattr(workspace.numba, "get_num_threads", lambda: 2)  # a pool, on any host
    out = np.zeros(8)
    workspace.over_cells(_fill_cells, out.size, out)  # the parent's pool
    with mp.get_context("fork").Pool(1) as pool:
        child, own_pool = pool.apply_async(_cells_in_child, ()).get(timeout=600)  # hang guard
    np.testing.assert_array_equal(child, np.arange(8.0))
    np.testing.assert_array_equal(out, np.arange(8.0))
    assert own_pool


def _fill_cells(start, step, out):
    for c in range(start, out.size, step):
        out[c] = c


def _cells_in_child():
    import os

    from plectrum.kernels import workspace

    out = np.zeros(8)
    workspace.over_cells(_fill_cells, out.size, out)
    return out, any(key[0] == os.getpid() for key in workspace._POOLS)


@pytest.mark.parametrize("zone", ["rising", "symmetric"])
def test_exact_cells_run_every_circuit_as_periodic_pluck_does(zone):
    """periodic_cells(method="exact") with a circuit runs its closed form per circuit phase,
    cell by cell what periodic_pluck(method="exact") gives (to 1e-9: the same kernel, so in
    practice bit for bit), varying the fields the eigensystems depend on too."""
    from plectrum import circuits
    from plectrum.design.maps import max_abs_displacement
    from plectrum.kernels.columns import EV_X, S_X

    base = plectrum.baseline()
    cells = {"omega": [0.03, 0.05, 0.17, 0.1], "w_d": [3.0, 1.5, 3.0, 6.0],
             "eta": [0.0146, 0.0146, 0.03, 0.0146]}
    for circ in (circuits.Battery(0.05, 0.01), circuits.Storage(10.0, 0.5),
                 circuits.SECE(0.9), circuits.SSHI(0.8, 0.05)):
        out = plectrum.periodic_cells(base, cells, revolutions=6, zone=zone, method="exact",
                                      circuit=circ, dt_sample=0.1)
        assert out["ok"].all() and (out["method"] == "exact").all()
        auto = plectrum.periodic_cells(base, cells, revolutions=6, zone=zone, circuit=circ,
                                       dt_sample=0.1)
        assert (auto["method"] == "exact").all()  # gamma = 0: auto takes the closed form
        for i in range(4):
            p = base.replace(**{k: v[i] for k, v in cells.items()})
            r = plectrum.periodic_pluck(p, revolutions=6, zone=zone, method="exact",
                                        circuit=circ)
            scale = max(1.0, abs(r.harvested_energy))
            assert abs(out["harvested_energy"][i] - r.harvested_energy) <= 1e-9 * scale
            assert abs(out["beam_work"][i] - r.trajectory.final_state[I_WORK]) <= 1e-9 * scale
            for key in ("impulse", "pass_harvested_energy", "max_contact_force"):
                np.testing.assert_allclose(out["passes"][key][i], r.passes[key].to_numpy(),
                                           rtol=1e-9, atol=1e-12)
            traj = r.trajectory
            assert out["max_displacement"][i] == pytest.approx(
                max_abs_displacement(traj.t, traj.samples[:, S_X], traj.events[:, EV_X]),
                rel=1e-9)
            assert out["harvested_energy"][i] == auto["harvested_energy"][i]
