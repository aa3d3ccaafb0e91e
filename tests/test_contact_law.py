"""Properties of the contact law (DESIGN.md) that every run must satisfy."""

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import plectrum
from plectrum.kernels.contact import geometric_separation_time


@settings(max_examples=40, deadline=None, derandomize=True)
@given(speed=st.floats(0.3, 120.0), w_d=st.floats(0.05, 8.0), gamma=st.floats(0.0, 0.05))
def test_single_pluck_invariants(speed, w_d, gamma):
    base = plectrum.baseline(w_d=w_d, gamma=gamma).with_speed(speed)
    t_geo = geometric_separation_time(base)
    res = plectrum.single_pluck(base, t_end=t_geo + 20.0, n_samples=2001, rtol=1e-9,
                                atol=1e-11)
    eps = res.episodes
    # episodes are ordered, disjoint, inside the zone; only the last may end geometrically
    assert eps["contact_start"].iloc[0] == 0.0
    assert np.all(eps["separation_time"].to_numpy() > eps["contact_start"].to_numpy())
    assert np.all(eps["contact_start"].to_numpy()[1:] > eps["separation_time"].to_numpy()[:-1])
    assert res.separation_time <= t_geo + 1e-12
    assert all(e == "loss" for e in eps["contact_end"].iloc[:-1])
    assert (res.contact_end == "geometric") == (abs(res.separation_time - t_geo) < 1e-12)
    # the force is kappa*delta >= 0 in contact and zero outside, the impulse positive
    s = res.series
    assert np.all(s["force"] >= -1e-6 * max(1.0, res.max_contact_force))
    assert np.all(s.loc[s["t"] > t_geo + 1e-9, "force"] == 0.0)
    assert res.impulse > 0.0
    assert res.max_contact_force >= s["force"].max() - 1e-9 * res.max_contact_force


def test_two_crossings_in_one_step_are_not_missed():
    """At rtol 1e-3 steps are long, yet all six episodes of the v_p = 0.5 pluck are found."""
    base = plectrum.baseline()
    loose = plectrum.single_pluck(base, speed=0.5, t_end=10.0, rtol=1e-3, atol=1e-5)
    tight = plectrum.single_pluck(base, speed=0.5, t_end=10.0, rtol=1e-12, atol=1e-14)
    assert len(tight.episodes) == 6
    assert len(loose.episodes) == len(tight.episodes)
    np.testing.assert_allclose(loose.episodes["contact_start"], tight.episodes["contact_start"],
                               atol=1e-2)


def test_pass_entering_above_the_beam_does_not_pluck():
    """Rising zone: a beam tip below u = 0 at the zone entry has delta > 0 there; no upward
    crossing follows while it moves down, so the pass does not pluck (Fig. 7b, second cycle)."""
    res = plectrum.periodic_pluck(plectrum.baseline(), omega=0.05, revolutions=2)
    rev = res.passes
    assert list(rev["plucked"]) == [True, False]
    entry = rev["zone_entry"].iloc[1]
    x_entry = np.interp(entry, res.series["t"], res.series["x"])
    assert x_entry < 0.0  # delta(entry) = 0 - x > 0


def test_periodic_zone_claims():
    """Which zone reproduces the paper: Fig. 7b (2nd cycle fails), Fig. 8 (1 then 4 fails)."""
    base = plectrum.baseline()
    f7b = plectrum.periodic_pluck(base, omega=0.05, revolutions=5, zone="rising")
    f8 = plectrum.periodic_pluck(base, omega=0.17, revolutions=5, zone="rising")
    assert 2 not in f7b.plucked_passes and 1 in f7b.plucked_passes
    assert f8.plucked_passes == [1]
    f8s = plectrum.periodic_pluck(base, omega=0.17, revolutions=5, zone="symmetric")
    assert f8s.plucked_passes != [1]
    assert math.isfinite(f8.rms_voltage)


def test_event_table_names_every_event():
    res = plectrum.single_pluck(plectrum.baseline(), speed=24.0, t_end=10.0)
    ev = res.trajectory.event_table
    assert list(ev["event"]) == ["zone_entry", "contact_start", "geometric", "zone_exit"]
    assert ev["t"].is_monotonic_increasing
