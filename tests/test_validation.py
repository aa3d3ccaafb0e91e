"""Bad input never becomes a wrong answer (issue 15): tolerances, sizes, method domains,
any finite phase, and a scan of written tables for NaN and inf."""

import math
import warnings

import numpy as np
import pandas as pd
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import plectrum
from plectrum import ParameterError, SimulationError, validation
from plectrum.kernels.contact import geometric_separation_time, zone_passes


def _refused(fn, name):
    with pytest.raises(ParameterError) as info:
        fn()
    assert info.value.name == name, str(info.value)
    return str(info.value)


@pytest.fixture
def no_compute(monkeypatch):
    """Fail loudly if a driver reaches the integrator: the refusal must come first."""
    from plectrum.kernels import engine

    def boom(*_a, **_k):
        raise AssertionError("computed before refusing")

    monkeypatch.setattr(engine, "run", boom)
    for name in ("mdtm_run", "mdtm_single_pluck", "exact_run", "zone_passes"):
        monkeypatch.setattr(plectrum.simulate, name, boom)


# --- tolerances -------------------------------------------------------------------------


@pytest.mark.parametrize(("rtol", "atol"), [(0.5, 1e-12), (1e300, 1e-12), (1e-20, 1e-12),
                                            (1e-10, 0.0), (1e-10, 1.0), (math.nan, 1e-12)])
def test_loose_or_absurd_tolerances_are_refused(rtol, atol, no_compute):
    name = "rtol" if not 1e-14 <= rtol <= 1e-3 or math.isnan(rtol) else "atol"
    msg = _refused(lambda: plectrum.single_pluck(plectrum.baseline(), 24.0, rtol=rtol,
                                                 atol=atol), name)
    assert "1e-14" in msg or "1e-18" in msg or "finite" in msg


def test_rtol_half_is_refused_in_periodic_and_sweeps(no_compute):
    base = plectrum.baseline()
    _refused(lambda: plectrum.periodic_pluck(base, omega=0.05, rtol=0.5), "rtol")


def test_taylor_accepts_the_error_study_tolerance():
    validation.check_solver(1e-15, 1e-15, "taylor")
    with pytest.raises(ParameterError):
        validation.check_solver(1e-15, 1e-15, "rk")


# --- size guard, before compute ---------------------------------------------------------


@pytest.mark.parametrize(("call", "name"), [
    (lambda b: plectrum.periodic_pluck(b, omega=0.05, revolutions=1_000_000_000), "revolutions"),
    (lambda b: plectrum.periodic_pluck(b, omega=1e-9, revolutions=5), "omega"),
    (lambda b: plectrum.periodic_pluck(b, omega=0.05, dt_sample=1e-7), "dt_sample"),
    (lambda b: plectrum.periodic_pluck(b, omega=0.05, t_end=1e300), "t_end"),
    (lambda b: plectrum.single_pluck(b, 24.0, n_samples=10**9), "n_samples"),
    (lambda b: plectrum.single_pluck(b, 24.0, n_samples=1e300), "n_samples"),
    (lambda b: plectrum.single_pluck(b, 24.0, t_end=1e300), "t_end"),
    (lambda b: plectrum.simulate.pluck_sweep(b, speeds=np.ones(10**6)), "sweep"),
])
def test_sizes_are_refused_before_compute(call, name, no_compute):
    msg = _refused(lambda: call(plectrum.baseline()), name)
    assert "limit" in msg or "<=" in msg  # the message names the limit


@pytest.mark.parametrize("field", ["kappa", "eta", "rho", "theta_e", "gamma"])
def test_a_hopelessly_stiff_model_is_refused_naming_the_parameter(field, no_compute):
    base = plectrum.baseline(**{field: 1e300})
    for method in ("rk", "taylor", "mdtm"):
        msg = _refused(lambda m=method: plectrum.single_pluck(base, 24.0, method=m), field)
        assert "too stiff" in msg


def test_a_stiff_but_feasible_contact_runs():
    res = plectrum.single_pluck(plectrum.baseline(kappa=1e8), 24.0, method="taylor",
                                n_samples=2)
    assert res.contact_end == "loss" and res.impulse == pytest.approx(48.0, rel=1e-4)


# --- mdtm's domain and its error estimate -----------------------------------------------


@pytest.mark.parametrize(("speed", "w_d", "name"), [
    (0.01, 3.0, "omega"),  # was impulse 0.575 against rk's 448.7
    (0.1, 3.0, "omega"),  # was 5.76 against 45.1
    (0.2, 3.0, "omega"),  # 2e-3 off: the slow forcing poles
])
def test_mdtm_refuses_outside_its_measured_domain(speed, w_d, name, no_compute):
    base = plectrum.baseline(w_d=w_d)
    msg = _refused(lambda: plectrum.single_pluck(base, speed, t_end=600.0, method="mdtm"), name)
    assert "rk or taylor" in msg
    assert str(validation.MDTM_MIN_OMEGA) in msg


@pytest.mark.parametrize(("speed", "w_d"), [(15.0, 200.0), (24.0, 299.9), (1.5, 10.0),
                                           (10.0, 299.9)])  # long chattering passes
def test_mdtm_is_exact_at_the_edge_of_its_verified_domain(speed, w_d):
    """Inside the verified box (omega >= 5e-3, zone pass <= 50): no check runs, and mdtm
    agrees with rk. Measured with OpenBLAS kernels SkylakeX, Haswell and Prescott: <= 3.1e-8
    for these four (w_d = 299.9 at v_p = 10, a 45-unit chattering pass), so 3e-7 (the box's
    stated accuracy) leaves a 10x margin for another CPU."""
    base = plectrum.baseline(w_d=w_d)
    rk = plectrum.single_pluck(base, speed, n_samples=2, rtol=1e-12, atol=1e-14)
    md = plectrum.single_pluck(base, speed, n_samples=2, method="mdtm")
    assert md.impulse == pytest.approx(rk.impulse, rel=3e-7)
    assert md.harvested_energy == pytest.approx(rk.harvested_energy, rel=3e-7)
    assert md.stats["mdtm_error_estimate"]["harvested_energy"] is None  # exact: no check run


@pytest.mark.parametrize(("speed", "w_d"), [(0.3, 3.0), (1.0, 0.5), (0.6, 10.0),
                                           (3.0, 299.9)])
def test_mdtm_checks_itself_where_its_accuracy_depends_on_the_cpu(speed, w_d):
    """omega < 5e-3 or a zone pass > 50 time units: the Pade's rank decisions differ between
    BLAS kernels (v_p = 0.3, w_d = 3: 9e-10 with SkylakeX, 1e-4 with Haswell or Prescott),
    so the result carries its estimate against taylor, and the estimate is right (its
    reference is taylor at rtol 1e-9: measured off by up to 1.6e-7 on slow plucks)."""
    base = plectrum.baseline(w_d=w_d)
    rk = plectrum.single_pluck(base, speed, n_samples=2, rtol=1e-12, atol=1e-14)
    md = plectrum.single_pluck(base, speed, n_samples=2, method="mdtm")
    est = md.stats["mdtm_error_estimate"]
    assert est["impulse"] is not None
    assert abs(md.impulse / rk.impulse - 1) <= est["impulse"] + 3e-7
    assert abs(md.harvested_energy / rk.harvested_energy - 1) <= est["harvested_energy"] + 3e-7


def test_mdtm_estimate_is_small_where_mdtm_is_good():
    """gamma = 1e-8: the closed form drifts by ~2e-5 (the error grows ~linearly in gamma),
    and the estimate sees that without a warning."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        res = plectrum.single_pluck(plectrum.baseline(gamma=1e-8), 24.0, t_end=50.0,
                                    method="mdtm")
    est = res.stats["mdtm_error_estimate"]
    assert est["impulse"] < 1e-9 and 1e-6 < est["harvested_energy"] < 1e-4


def test_mdtm_gamma_nonzero_warns_with_the_estimate_in_stats():
    base = plectrum.baseline(gamma=0.1)
    with pytest.warns(validation.MdtmAccuracyWarning, match="differ from taylor"):
        res = plectrum.single_pluck(base, 24.0, method="mdtm")
    est = res.stats["mdtm_error_estimate"]
    assert est["harvested_energy"] > 0.9  # 0.36 for 197.7: the estimate sees it
    assert est["threshold"] == validation.MDTM_WARN_THRESHOLD


def test_mdtm_gamma_zero_is_silent_and_its_dissipation_is_filled():
    base = plectrum.baseline()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        md = plectrum.periodic_pluck(base, omega=0.05, revolutions=3, method="mdtm")
    ref = plectrum.periodic_pluck(base, omega=0.05, revolutions=3, method="taylor", rtol=1e-12,
                                  atol=1e-14)
    assert np.all(np.isfinite(md.trajectory.final_state))
    np.testing.assert_allclose(md.trajectory.final_state, ref.trajectory.final_state,
                               rtol=1e-7, atol=1e-7)
    assert not md.trajectory.event_table["dissipated"].isna().any()


@pytest.mark.parametrize("fields,named", [({"omega": 1e-3}, "omega="),
                                          ({"omega": 0.02, "w_d": 299.0}, "w_d=")])
def test_mdtm_refusal_names_the_slow_field(fields, named):
    """At gamma = 0 with every MDTM_VERIFIED field in range, a check that ran because the run
    is slow (omega or a long zone pass) and failed names omega or w_d (it raised a bare
    StopIteration looking for a field out of range)."""
    from types import SimpleNamespace

    params = plectrum.baseline(**fields)
    assert validation.mdtm_needs_reference(params)
    stub = SimpleNamespace(params=params, impulse=2.0, harvested_energy=1.0, stats={})
    with pytest.raises(SimulationError) as info:
        validation.judge_mdtm(stub, 1.0, 1.0)  # impulse off by 100 %
    assert str(info.value).startswith(named)


def test_mdtm_outside_its_verified_box_is_checked_and_refused_when_wrong():
    """kappa = 1e12 (verified: 1 ... 1000): mdtm gave an impulse of 1.9e11 for 48."""
    with pytest.raises(SimulationError) as info:
        plectrum.single_pluck(plectrum.baseline(kappa=1e12), 24.0, method="mdtm", n_samples=2)
    assert str(info.value).startswith("kappa=1000000000000.0: outside the range")
    ok = plectrum.single_pluck(plectrum.baseline(kappa=3000.0), 24.0, method="mdtm")
    assert ok.stats["mdtm_error_estimate"]["impulse"] < validation.MDTM_WARN_THRESHOLD


def test_mdtm_refuses_large_gamma(no_compute):
    _refused(lambda: plectrum.single_pluck(plectrum.baseline(gamma=2.0), 24.0,
                                           method="mdtm"), "gamma")


def test_negative_gamma_mdtm_refused_rk_explains_the_escape():
    base = plectrum.baseline(gamma=-0.1)
    msg = _refused(lambda: plectrum.single_pluck(base, 24.0, method="mdtm"), "gamma")
    assert "1/(4|gamma|)" in msg
    for method in ("rk", "taylor"):
        with pytest.raises(SimulationError) as info:
            plectrum.single_pluck(base, 24.0, method=method)
        text = str(info.value)
        assert text.startswith("gamma=-0.1: the beam escaped over the softening barrier")
        assert "1/(4|gamma|) = 2.5" in text


def test_small_negative_gamma_inside_the_well_is_supported():
    res = plectrum.single_pluck(plectrum.baseline(gamma=-1e-4), 30.0, n_samples=2)
    assert math.isfinite(res.harvested_energy) and res.harvested_energy > 0


# --- any accepted phase -----------------------------------------------------------------


@pytest.mark.parametrize("phi0", [1e6, -1e6, 12345.678, 7.0, -7.0])
def test_zone_passes_for_any_accepted_phase(phi0):
    b = plectrum.baseline(omega=0.05, phi0=phi0)
    assert 0.0 <= abs(b.phi0) < 2 * math.pi
    for zone in ("rising", "symmetric"):
        entry, exit_ = zone_passes(b, zone, 0.0, 5)
        assert np.all(exit_ > entry) and np.all(np.diff(entry) > 0)
        np.testing.assert_allclose(np.diff(exit_), 2 * math.pi / b.omega, rtol=1e-12)


@pytest.mark.parametrize("phi0", [1e300, -1e300, 1e16, 1.000001e6])
def test_a_phase_beyond_float_resolution_is_refused(phi0):
    """|phi0| > 1e6: its value mod 2 pi is rounding noise (the spacing of doubles at 1e16 is
    2 rad), so it is refused naming the field rather than silently reduced."""
    with pytest.raises(plectrum.ParameterError, match=r"phi0.*\|phi0\| <= 1e\+06"):
        plectrum.baseline(phi0=phi0)


def test_a_large_resolvable_phase_runs_like_its_reduced_phase():
    res = plectrum.periodic_pluck(plectrum.baseline(phi0=1e6), omega=0.05, revolutions=3)
    ref = plectrum.periodic_pluck(plectrum.baseline(phi0=math.fmod(1e6, 2 * math.pi)),
                                  omega=0.05, revolutions=3)
    assert res.summary() == ref.summary()


def test_phases_within_a_turn_are_kept_exactly():
    assert plectrum.baseline(phi0=2 * math.pi / 3).phi0 == 2 * math.pi / 3


# --- no NaN or inf in written tables -----------------------------------------------------


def test_nonfinite_scan_finds_nan_and_inf(tmp_path, nonfinite_cells):
    from plectrum.tables import write_table

    (tmp_path / "a").mkdir()
    write_table(pd.DataFrame({"x": [1.0, 2.0], "y": [np.nan, 1.0]}), tmp_path / "a/t.csv")
    write_table(pd.DataFrame({"z": [np.inf, 0.0], "s": ["a", "b"]}), tmp_path / "b.parquet")
    assert nonfinite_cells(tmp_path) == [("a/t.csv", "y", 1), ("b.parquet", "z", 1)]
    assert nonfinite_cells(tmp_path, allow=[("t.csv", "y")]) == [("b.parquet", "z", 1)]


def test_write_table_refuses_a_format_before_touching_disk(tmp_path):
    from plectrum.tables import write_table

    with pytest.raises(ValueError, match="'.xlsx'"):
        write_table(pd.DataFrame({"x": [1.0]}), tmp_path / "new/t.xlsx")
    assert not (tmp_path / "new").exists()


def test_library_results_are_finite():
    """What the drivers return for the workflow's scenarios has no NaN (revolutions table
    aside: an unplucked pass has no contact time)."""
    base = plectrum.baseline()
    single = plectrum.single_pluck(base, 24.0, t_end=50.0, n_samples=101, method="mdtm")
    assert np.all(np.isfinite(single.series.to_numpy(dtype=float)))
    per = plectrum.periodic_pluck(base, omega=0.05, revolutions=3, method="mdtm")
    assert np.all(np.isfinite(per.series.to_numpy(dtype=float)))


# --- the closed forms' cancellation limit (issue 26) ---------------------------------------

TINY = plectrum.baseline(w_d=1e-6)


def test_a_pluck_the_closed_forms_cannot_resolve_is_refused():
    """w_d = 1e-6 at v_p = 24: exact and mdtm gave an impulse of 9.7e-16 where rk, taylor and
    the hand estimate kappa v_p t_c^2 / 2 (t_c = asin(w_d/R)/omega) give 6.588e-12."""
    for method in ("exact", "mdtm"):
        with pytest.raises(ParameterError, match=r"w_d.*cancel.*use rk or taylor"):
            plectrum.single_pluck(TINY, speed=24.0, t_end=500.0, method=method)
    p = TINY.with_speed(24.0)
    t_c = math.asin(p.w_d / p.R) / p.omega
    hand = p.kappa * 24.0 * t_c**2 / 2  # delta = v_p t - x, x << delta over the contact
    for method in ("rk", "taylor"):
        r = plectrum.single_pluck(TINY, speed=24.0, t_end=500.0, method=method, n_samples=2)
        # the beam moves by ~impulse * t_c ~ 3e-19 << delta ~ 1e-6 over the contact: the hand
        # estimate is exact to ~1e-12 relative, the integrators to their rtol
        assert r.impulse == pytest.approx(hand, rel=1e-8), method


def test_the_batch_and_the_sweep_respect_the_cancellation_limit():
    from plectrum.kernels import closedform, exact

    base = plectrum.baseline()
    w_min = closedform.min_overlap(90.0, base.kappa)  # v_p = R omega = 90 at omega = 0.3
    cells = {"omega": [0.3, 0.3], "w_d": [0.5 * w_min, 2.0 * w_min]}
    out = plectrum.periodic_cells(base, cells, revolutions=2)
    assert list(out["method"]) == ["taylor", "exact"]  # auto: the closed form where accurate
    with pytest.raises(ParameterError, match="w_d"):
        plectrum.periodic_cells(base, cells, revolutions=2, method="exact")
    with pytest.raises(ParameterError, match="overlaps"):
        exact.sweep(base, [90.0], [0.5 * w_min])


@settings(max_examples=30, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(kappa=st.floats(10.0, 1000.0), speed=st.floats(0.5, 90.0),
       log_w=st.floats(math.log10(3e-4), math.log10(3.0)))
def test_every_accepted_closed_form_pluck_agrees_with_taylor(kappa, speed, log_w):
    """Over the accepted range of kappa, v_p and w_d (down to the closed forms' limit), exact
    is within 3e-7 of taylor at rtol 1e-13 (rk and taylor agree to 5e-11 there; the largest
    exact error measured inside the limit is 1.2e-7, slow plucks near the limit: 2.5x margin
    for another CPU's rounding), and mdtm is either within its verified box's 3e-7 or carries
    an error estimate that is right to 3e-7 (the estimate's reference is taylor at rtol 1e-9,
    measured off by up to 1.6e-7 on slow plucks). No accepted input is silently wrong."""
    p = plectrum.baseline(kappa=kappa, w_d=10.0**log_w)
    ref = plectrum.single_pluck(p, speed=speed, t_end=30.0, method="taylor", n_samples=2,
                                rtol=1e-13, atol=1e-18)

    def err(r):
        return max(abs(r.impulse / ref.impulse - 1),
                   abs(r.harvested_energy / ref.harvested_energy - 1))

    for method in ("exact", "mdtm"):
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", validation.MdtmAccuracyWarning)
                r = plectrum.single_pluck(p, speed=speed, t_end=30.0, method=method,
                                          n_samples=2)
        except ParameterError as exc:
            assert exc.name == "w_d" and "cancel" in str(exc)
            continue
        if method == "exact":
            assert err(r) <= 3e-7, (method, err(r))
            continue
        est = r.stats["mdtm_error_estimate"]
        if est["impulse"] is None:  # inside the verified box: unchecked, so it must be right
            assert err(r) <= 3e-7, (method, err(r))
        else:
            assert err(r) <= max(est["impulse"], est["harvested_energy"]) + 3e-7


@settings(max_examples=25, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(eta=st.floats(0.0, 1.0), gamma=st.floats(0.0, 0.1), log_kappa=st.floats(0.0, 3.0),
       log_rho=st.floats(-1.0, math.log10(30.0)), log_theta=st.floats(-3.0, 0.0),
       log_w=st.floats(-6.0, math.log10(299.0)), log_v=st.floats(math.log10(0.05), 2.0))
def test_rk_and_taylor_agree_over_the_accepted_range(eta, gamma, log_kappa, log_rho,
                                                     log_theta, log_w, log_v):
    """The two integrators, independent steppers with the same event loop, over every model
    parameter's range down to w_d = 1e-6: impulse and harvested energy agree to 1e-7
    relative, or to 1e-12 absolute where a quantity is of the order of atol (w_d = 1e-6: an
    energy of ~1e-24, which both resolve only to atol)."""
    p = plectrum.Parameters(eta=eta, gamma=gamma, kappa=10.0**log_kappa, R=300.0, omega=0.1,
                            phi0=0.0, w_d=10.0**log_w, rho=10.0**log_rho,
                            theta_e=10.0**log_theta)
    speed = 10.0**log_v
    t_end = geometric_separation_time(p.with_speed(speed)) + 30.0
    runs = [plectrum.single_pluck(p, speed, t_end=t_end, n_samples=2, method=m, rtol=1e-12,
                                  atol=1e-14) for m in ("rk", "taylor")]
    for q in ("impulse", "harvested_energy"):
        a, b = (getattr(r, q) for r in runs)
        assert a == pytest.approx(b, rel=1e-7, abs=1e-12), (q, a, b)


def test_periodic_span_bound_counts_passes_of_n_plectra():
    """With N plectra a pass comes every 2 pi / (N omega): 5000 passes of 4 plectra at
    omega = 0.02 span ~3.9e5 time units (inside MAX_SPAN = 1e6), not the 1.6e6 that one pass
    per revolution would make; with one plectrum the same run is refused naming omega."""
    four = plectrum.baseline(omega=0.02, n_plectra=4)
    validation.check_periodic(four, "taylor", 5000, "rising", None, 100.0, 1e-10, 1e-12)
    with pytest.raises(ParameterError, match="omega=0.02: with revolutions=5000"):
        validation.check_periodic(four.replace(n_plectra=1), "taylor", 5000, "rising", None,
                                  100.0, 1e-10, 1e-12)
