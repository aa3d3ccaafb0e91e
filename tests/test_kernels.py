"""Unit tests of the small numerical pieces: the DP5 and Taylor steppers on a linear ODE with
a known solution, and the root-finding updates of plectrum.kernels.roots."""

import math

import numpy as np
import pytest
from numba import njit
from scipy.linalg import expm

import plectrum
from plectrum.kernels import rk, roots, taylor
from plectrum.kernels.workspace import CARRY, CARRY_NONE, CARRY_PENDING, new_workspace

BASE = plectrum.baseline()
FREE = np.array([[0, 1, 0], [-1, -BASE.eta, 1], [0, -BASE.theta_e, -BASE.rho]])
S0 = np.array([1.0, -0.3, 0.05, 0, 0, 0, 0])


def _fixed_steps(stepper, n, t_end=2.0):
    """n equal steps of the free (release, gamma = 0) system from S0; returns x, v, y."""
    p = BASE.kernel_array()
    ws = new_workspace()
    prepare, step = stepper
    s = S0.copy()
    h = t_end / n
    ws.flags[CARRY] = CARRY_NONE
    for i in range(n):
        prepare(i * h, s, h, False, p, ws, 1e-3, 1e-3, t_end)
        _, _, h_done, _ = step(i * h, s, h, False, p, ws, 1e-3, 1e-3)
        assert h_done == h
        s = ws.s_new.copy()
        ws.flags[CARRY] = CARRY_PENDING  # as the event loop does after an accepted step
    return s[:3]


def test_dp5_converges_at_fifth_order():
    exact = expm(FREE * 2.0) @ S0[:3]
    errs = [np.max(np.abs(_fixed_steps((rk.dp_prepare, rk.dp_stepper_step), n) - exact))
            for n in (20, 40, 80)]
    orders = [math.log2(errs[i] / errs[i + 1]) for i in range(2)]
    assert all(4.7 < o < 5.5 for o in orders), orders


def test_dp5_dense_output_is_fourth_order_inside_a_step():
    p = BASE.kernel_array()
    ws = new_workspace()
    errs = []
    for h in (0.2, 0.1):
        ws.flags[CARRY] = CARRY_NONE
        rk.dp_prepare(0.0, S0, h, False, p, ws, 1e-3, 1e-3, 1.0)
        _, n_coef, _, _ = rk.dp_stepper_step(0.0, S0, h, False, p, ws, 1e-3, 1e-3)
        theta = 0.37
        x = sum(ws.poly[0, k] * theta**k for k in range(n_coef))
        errs.append(abs(x - (expm(FREE * theta * h) @ S0[:3])[0]))
    assert 4.5 < math.log2(errs[0] / errs[1]) < 6.0  # local error h^5 of a 4th-order interpolant


def test_taylor_step_is_exact_to_its_tolerance():
    """One Taylor step of its own (Jorba-Zou) size: error <= 1e-12 against expm."""
    p = BASE.kernel_array()
    ws = new_workspace()
    _, _, h, _ = taylor.taylor_stepper_step(0.0, S0, 10.0, False, p, ws, 1e-12, 1e-12)
    assert 0.2 < h < 2.0  # order ~15 on a unit-frequency oscillator
    np.testing.assert_allclose(ws.s_new[:3], expm(FREE * h) @ S0[:3], atol=1e-12)


@njit(cache=True)
def _cos_root(a, b):
    fa, fb = math.cos(a), math.cos(b)
    side = 0
    n = 0
    for _ in range(roots.MAX_ITER):
        c = roots.secant_point(a, fa, b, fb)
        fc = math.cos(c)
        n += 1
        if fc == 0.0:
            return c, n
        a, fa, b, fb, side = roots.illinois_update(a, fa, b, fb, side, c, fc)
        if roots.bracket_small(a, b, 4e-16):
            break
    return roots.secant_point(a, fa, b, fb), n


@njit(cache=True)
def _golden_peak(a, b, x0):
    c, d = roots.golden_start(a, b)
    fc, fd = -(c - x0) ** 2, -(d - x0) ** 2
    while b - a > 1e-10:
        a, b, c, d, fc, fd, x, is_c = roots.golden_update(a, b, c, d, fc, fd)
        if is_c:
            fc = -(x - x0) ** 2
        else:
            fd = -(x - x0) ** 2
    return 0.5 * (a + b)


def test_illinois_finds_the_root_superlinearly():
    root, n = _cos_root(0.0, 3.0)
    assert root == pytest.approx(math.pi / 2, abs=1e-15)
    assert n < 15  # bisection would need ~50 halvings


def test_golden_section_finds_the_peak():
    assert _golden_peak(-1.0, 4.0, 0.7321) == pytest.approx(0.7321, abs=1e-9)


def test_recurrence_samples_equal_an_exponential_per_sample():
    """On a uniform grid the samples come from z_{k+1} = z_k e^{p dt} (re-anchored every
    REANCHOR samples); they equal an exact exponential per sample to 1e-12 over 4501 samples
    of a pluck-sized release (amplitude ~30, 450 time units)."""
    from plectrum.kernels import closedform

    poles = np.array([-0.0073 + 0.9999j, -0.0073 - 0.9999j, -4.7795 + 0j])
    residues = np.array([15.0 - 3.0j, 15.0 + 3.0j, -0.4 + 0j])
    t = np.linspace(0.125, 450.125, 4501)
    rows = np.ascontiguousarray(np.stack([residues, residues * poles]))
    out = np.empty((t.size, 2))
    closedform.sample_rows(0.125, poles, rows, t, out)
    powers = np.zeros(3, np.int64)
    exact_x = np.array([closedform.cf_value(0.125, poles, residues, powers, tk, 0) for tk in t])
    exact_v = np.array([closedform.cf_value(0.125, poles, residues, powers, tk, 1) for tk in t])
    np.testing.assert_allclose(out[:, 0], exact_x, rtol=0, atol=1e-12)
    np.testing.assert_allclose(out[:, 1], exact_v, rtol=0, atol=1e-12)


@pytest.mark.parametrize("n_poles, n_rows, uniform", [
    (3, 2, True), (4, 3, True), (4, 4, True), (5, 3, True), (4, 3, False)])
def test_every_sampler_path_equals_an_exponential_per_sample(n_poles, n_rows, uniform):
    """The unrolled sampler (<= 4 poles and rows on a uniform grid), the array loop (more
    poles) and a non-uniform grid (an exponential per sample) agree with direct evaluation to
    1e-12, with a fast-decaying mode (rho-like, -4.78) whose exponential underflows mid-run:
    decayed modes are zeroed at an anchor and blocks are shortened so none turns subnormal."""
    from plectrum.kernels import closedform

    rng = np.random.default_rng(n_poles * 10 + n_rows)
    poles = np.concatenate([[-0.0073 + 0.9999j, -0.0073 - 0.9999j, -4.7795 + 0j],
                            1j * rng.uniform(0.1, 2.0, n_poles - 3)])[:n_poles]
    rows = rng.normal(size=(n_rows, n_poles)) + 1j * rng.normal(size=(n_rows, n_poles))
    t = np.linspace(0.125, 450.125, 4501)
    if not uniform:
        t = np.sort(rng.uniform(0.125, 450.125, 4501))
    out = np.empty((t.size, n_rows))
    closedform.sample_rows(0.125, poles, rows, t, out)
    exact = (rows[None, :, :] * np.exp(poles[None, None, :] * (t[:, None, None] - 0.125)))
    np.testing.assert_allclose(out, exact.real.sum(axis=2), rtol=0, atol=1e-12)


def test_decayed_modes_shorten_the_recurrence_blocks():
    """A mode falling faster than e^-MAX_DECAY per REANCHOR samples gets shorter blocks."""
    from plectrum.kernels import closedform

    slow = np.array([-0.01 + 1j])
    fast = np.array([-4.7795 + 0j])
    assert closedform._block(slow, 0.1, True) == closedform.REANCHOR
    assert closedform._block(fast, 1.0, True) == int(closedform.MAX_DECAY / 4.7795)
    assert closedform._block(fast, 1.0, False) == 1


def test_forced_amplitude_solves_the_forced_system():
    """Cramer's rule for (i omega I - A_c) w = (0, kappa R, 0) equals LAPACK's solve (1e-13)."""
    import plectrum
    from plectrum.kernels import exact

    sys_ = exact.system(plectrum.baseline())
    for om in (0.01, 0.17, 1.3):
        A = sys_.A_c
        ref = np.linalg.solve(1j * om * np.eye(3) - A, np.array([0, 2.5, 0], complex))
        got = exact.forced_amplitude(A, om, 2.5)
        np.testing.assert_allclose(got, ref, rtol=1e-13, atol=0)


def test_folded_pair_sampler_equals_an_exponential_per_sample():
    """A lean release after folding (one term for the conjugate pair, one real mode) takes
    the sampler's fast path, whose real mode is a real multiply per sample: 1e-12 against an
    exponential per sample, through the decaying mode's underflow."""
    from plectrum.kernels import closedform

    poles = np.array([-0.0073 + 0.9999j, -4.7795 + 0j])
    rows = np.array([[30.0 - 6.0j, -0.8 + 0.0j], [0.2 + 1.5j, 0.05 + 0.0j]])
    t = np.linspace(0.125, 450.125, 4501)
    out = np.empty((t.size, 2))
    closedform.sample_rows(0.125, poles, rows, t, out)
    exact = (rows[None, :, :] * np.exp(poles[None, None, :] * (t[:, None, None] - 0.125)))
    np.testing.assert_allclose(out, exact.real.sum(axis=2), rtol=0, atol=1e-12)


@pytest.mark.parametrize("eta", [0.0146, 3.5])  # an underdamped and an overdamped release
def test_folded_modes_reproduce_the_matrix_exponential(eta):
    """exact.mode_weights folds each conjugate pair into one term of weight 2 (pairs first,
    real modes next, partners last, real eigenvalues exactly real); the folded closed form
    equals expm(A t) z0 to 1e-12 relative."""
    from scipy.linalg import expm

    import plectrum
    from plectrum.kernels import exact

    p = plectrum.baseline(eta=eta)
    sys_ = exact.system(p)
    w = sys_.w_f
    assert list(w) == sorted(w, reverse=True)  # 2s, 1s, 0s
    assert np.all(sys_.mu[w == 1.0].imag == 0.0)
    assert (w == 2.0).sum() == (w == 0.0).sum() == (1 if eta < 2 else 0)
    A = np.array([[0, 1, 0], [-1, -eta, 1], [0, -p.theta_e, -p.rho]], float)
    z0 = np.array([1.5, -0.7, 0.3])
    c = sys_.Vf_inv @ z0 * w
    for t in (0.0, 0.37, 5.0, 40.0):
        folded = (sys_.Vf * (c * np.exp(sys_.mu * t))[None, :]).sum(axis=1).real
        ref = expm(A * t) @ z0
        np.testing.assert_allclose(folded, ref, rtol=1e-12, atol=1e-14)


def test_hot_kernels_run_without_numba_runtime():
    """The event loop, the exact run and the closed-form searches and samplers are compiled
    with workspace.KERNEL (no reference counts; docs/architecture.md, speed rules); their
    allocating wrappers are not (they must allocate)."""
    from plectrum.kernels import closedform, engine, exact, exact_circuit
    from plectrum.kernels.workspace import KERNEL

    assert KERNEL == {"cache": True, "_nrt": False}
    kernels = [exact._run_kernel, exact._advance, exact._contact_phase,
               exact._release_phase, exact._close_phase, exact._sample_phase,
               closedform.first_switch_kernel, closedform.max_indentation_kernel,
               closedform.max_abs_kernel, closedform.sample_rows_kernel,
               closedform.sample_simple_kernel, closedform._sample_small,
               closedform._scan_chunk, closedform._root, closedform.cf_value,
               closedform.first_fall_kernel, exact_circuit._loop, exact_circuit._first_event]
    wrappers = [engine.run_with, exact.exact_kernel, closedform.first_switch,
                exact_circuit.run_kernel,
                closedform.sample_rows, closedform.new_scratch, exact.new_exact_work]
    assert all(k.targetoptions.get("_nrt") is False for k in kernels)
    # the event loop is an overload compiled per stepper (engine._loop_for), with KERNEL
    import inspect

    assert "@overload(_loop, prefer_literal=True, jit_options=KERNEL)" in inspect.getsource(engine)
    assert all(w.targetoptions.get("_nrt", True) is not False for w in wrappers)


def test_first_fall_finds_a_fall_a_dip_and_no_fall():
    """closedform.first_fall_kernel on g = A + cos(t) = Re(A e^{0 t} + e^{i t}) from t = 0:
    the first fall at arccos(-A) (A = 0.5: a plain sign change; A = 0.9999: a dip 0.028 wide
    between two positive ends of a 0.39-wide scan cell, found by the slope's sign change),
    none for A = 1.01. A guard that starts at rounding level, g = 4e-16 - 1e-7 sin t +
    (1 - cos t) (a dip to -5e-15 within 2e-7 of the start, then up), is a fall with the
    first cell's dip check and none without it (first_dip False: the phase's own guard
    just reached)."""
    from plectrum.kernels import closedform

    poles = np.array([0.0, 1j])
    powers = np.zeros(2, np.int64)
    cw = closedform.new_scratch(2)
    p0 = 0.0 * plectrum.baseline().kernel_array()  # no plectrum
    for A in (0.5, 0.9999):
        t = closedform.first_fall_kernel(0.0, poles, np.array([A, 1.0 + 0j]), powers, p0,
                                         0.0, 10.0, False, cw)
        assert t == pytest.approx(np.arccos(-A), abs=1e-13)
    assert np.isnan(closedform.first_fall_kernel(0.0, poles, np.array([1.01, 1.0 + 0j]),
                                                 powers, p0, 0.0, 10.0, False, cw))
    # Re(a0 + a1 e^{it}), a0 = 1 + 4e-16, a1 = -1 + 1e-7 i: a0 - cos t - 1e-7 sin t
    start = np.array([1.0 + 4e-16, -1.0 + 1e-7j])
    with_dip = closedform.first_fall_kernel(0.0, poles, start, powers, p0, 0.0, 3.0, True,
                                             cw)
    assert 0.0 < with_dip < 1e-7
    assert np.isnan(closedform.first_fall_kernel(0.0, poles, start, powers, p0, 0.0, 3.0,
                                                 False, cw))


def test_mode_weights_refuse_an_eigenvalue_without_its_conjugate():
    from plectrum.kernels import exact

    ev = np.array([-1.0 + 2.0j, -3.0 + 0j, -0.5 + 1.0j])
    with pytest.raises(RuntimeError, match="conjugate"):
        exact.mode_weights(ev, np.eye(3, dtype=complex))
    ev, V, w = exact.mode_weights(np.array([-3.0 + 1e-17j, -1 - 2j, -1 + 2j]),
                                   np.eye(3, dtype=complex))
    assert list(w) == [2.0, 1.0, 0.0] and ev[0] == -1 + 2j and ev[1] == -3.0
    np.testing.assert_array_equal(V[:, 0], np.eye(3)[:, 2])  # the columns follow the modes
