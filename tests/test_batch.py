"""The compiled Python API: batch == single, out= paths, checked-argument errors.

References: the checked single call (itself tested against SymPy in test_codegen) for the batch and fast
paths; NumPy for the shapes.
"""

import numpy as np
import pytest

from armguard.runtime import load_model
from support import states


@pytest.fixture(scope="module", params=["planar2", "arm3"])
def model(request):
    return load_model(request.param)


def _batch_states(m, k=12, seed=3):
    rows = list(states(m.spec, k=k, seed=seed))
    return [np.array([r[i] for r in rows]) for i in range(5)]


def test_batch_equals_single(model):
    m = model
    q, qd, qdd, v, w = _batch_states(m)
    a = m.nominal_base_params * np.linspace(0.5, 1.5, m.p_b)
    Yb = m.regressor(q, qd, qdd)
    Ysb = m.regressor_sl(q, qd, v, w)
    Hb, Cb, Gb = m.H(q, a), m.C(q, qd, a), m.G(q, a)
    tb = m.inverse_dynamics(q, qd, qdd, a)
    assert Yb.shape == (len(q), m.n, m.p_b) and Hb.shape == (len(q), m.n, m.n) and Gb.shape == (len(q), m.n)
    for k in range(len(q)):
        np.testing.assert_array_equal(Yb[k], m.regressor(q[k], qd[k], qdd[k]))
        np.testing.assert_array_equal(Ysb[k], m.regressor_sl(q[k], qd[k], v[k], w[k]))
        np.testing.assert_array_equal(Hb[k], m.H(q[k], a))
        np.testing.assert_array_equal(Cb[k], m.C(q[k], qd[k], a))
        np.testing.assert_array_equal(Gb[k], m.G(q[k], a))
        np.testing.assert_array_equal(tb[k], m.inverse_dynamics(q[k], qd[k], qdd[k], a))
    # a multi-output function, broadcast arguments mixed with per-state ones
    f = m.functions["momentum"]
    p, beta = f.batch(q, qd, a)
    for k in range(len(q)):
        p1, b1 = f(q[k], qd[k], a)
        np.testing.assert_array_equal(p[k], p1)
        np.testing.assert_array_equal(beta[k], b1)
    # a batch leaves the single-call buffers alone
    f_sl = m.functions["regressor_sl"]
    one = f_sl(q[0], qd[0], v[0], w[0])
    m.regressor_sl(q, qd, v, w)
    np.testing.assert_array_equal(f_sl.outputs[0], one.T.ravel())


def test_batch_out_and_errors(model):
    m = model
    q, qd, qdd, _, _ = _batch_states(m, k=5)
    out = np.empty((5, m.p_b, m.n)).transpose(0, 2, 1)
    assert m.regressor(q, qd, qdd, out=out) is out
    np.testing.assert_array_equal(out, m.regressor(q, qd, qdd))
    with pytest.raises(ValueError, match="out 'Y'"):
        m.regressor(q, qd, qdd, out=np.empty((5, m.n, m.p_b)))          # C-ordered per state: refused
    with pytest.raises(ValueError, match=r"argument 'qd' has 4 states"):
        m.regressor(q, qd[:4], qdd)
    bad = qdd.copy()
    bad[2, 0] = np.nan
    with pytest.raises(ValueError, match="argument 'qdd' has non-finite"):
        m.regressor(q, qd, bad)


def test_fast_path_matches_checked(model):
    m = model
    for q, qd, qdd, v, w in states(m.spec, k=4, seed=5):
        f = m.functions["regressor_sl"]
        ref = m.regressor_sl(q, qd, v, w)
        out = np.empty((m.n, m.p_b), order="F")
        assert f.fast(q, qd, v, w, out=out) is out
        np.testing.assert_array_equal(out, ref)
        out_c = np.empty((m.n, m.p_b))                    # C order: C cannot write into it, copied instead
        f.fast(q, qd, v, w, out=out_c)
        np.testing.assert_array_equal(out_c, ref)
        np.testing.assert_array_equal(f.fast(q, qd, v, w), ref)         # its own buffer without out=
        np.testing.assert_array_equal(f.fast(list(q), qd, v, w), ref)   # lists through the fallback copy
        g = m.functions["G"]
        tau = np.empty(m.n)
        g.fast(q, m.nominal_base_params, out=tau)
        np.testing.assert_array_equal(tau, m.G(q))
        # the out= slot does not disturb the function's own buffers (what the controllers read)
        g(q, 2 * m.nominal_base_params)
        g.fast(q, m.nominal_base_params, out=tau)
        np.testing.assert_array_equal(g.outputs[0], m.G(q, 2 * m.nominal_base_params))


def test_checked_errors_name_the_argument(model):
    m = model
    f = m.functions["regressor_sl"]
    q = np.zeros(m.n)
    f(q + 0.3, q + 0.2, q + 0.1, q + 0.4)                 # fills the buffers: the next calls must not reuse them
    with pytest.raises(TypeError, match=r"takes 4 arguments .*got 3; missing 'qr_dd'"):
        f(q, q, q)
    with pytest.raises(TypeError, match=r"missing 'qr_dd'"):
        f.fast(q, q, q)
    with pytest.raises(TypeError, match=r"argument 'qd' is None"):
        f(q, None, q, q)
    with pytest.raises(ValueError, match=rf"argument 'qr_d' must have shape \({m.n},\), got \({m.n + 1},\)"):
        f(q, q, np.zeros(m.n + 1), q)
    with pytest.raises(TypeError, match=r"argument 'q' is not numeric"):
        f("abc", q, q, q)
    for bad in (np.nan, np.inf, -np.inf):
        x = q.copy()
        x[-1] = bad
        with pytest.raises(ValueError, match=r"argument 'qd' has non-finite entries at \[%d\]" % (m.n - 1)):
            m.regressor_sl(q, x, q, q)
    with pytest.raises(ValueError, match="out 'Y'"):
        f(q, q, q, q, out=np.empty(3))
    # the unchecked path lets NaN through (downstream fault checks see it)
    x = q.copy()
    x[-1] = np.nan                                          # (arm3's regressor does not depend on q1)
    assert np.isnan(f.fast(x, q, q, q)).any()


def test_bounds_may_be_infinite_but_not_nan(model):
    m = model
    f = m.functions["adaptive_step"]
    n, pb = m.n, m.p_b
    z = np.zeros(n)
    args = [z, z, z, z, z, m.nominal_base_params, np.ones(n), np.ones(n), np.ones(pb), 1e-3, 1.0,
            np.full(pb, -np.inf), np.full(n, np.inf)]
    out = f(*args)
    assert all(np.isfinite(o).all() for o in out)
    args[12] = np.full(n, np.nan)
    with pytest.raises(ValueError, match="argument 'tau_max' has NaN"):
        f(*args)
    args[12] = np.full(n, np.inf)
    args[9] = np.inf
    with pytest.raises(ValueError, match="argument 'dt' has non-finite"):
        f(*args)


def test_pinocchio_three_call_slotine_li_matches(model):
    """The bench's Pinocchio Slotine-Li construction (3 regressor calls + friction columns) is an independent
    reference for the compiled Y_SL: same torque Y_SL a on random states (Pinocchio's own frames)."""
    pin = pytest.importorskip("pinocchio")
    from armguard.runtime.bench.kernels import _pinocchio_sl, pinocchio_model

    m = model
    pm = pinocchio_model(m.spec)
    data = pm.createData()
    pi = np.concatenate([np.r_[np.asarray(pm.inertias[i + 1].toDynamicParameters()), lk.Fv, lk.Fc]
                         for i, lk in enumerate(m.spec.links)])
    out = np.zeros((m.n, 12 * m.n))
    for q, qd, _, v, w in states(m.spec, k=5, seed=9):
        ref = _pinocchio_sl(pin, pm, data, q, qd, v, w, out) @ pi
        np.testing.assert_allclose(m.regressor_sl(q, qd, v, w) @ m.nominal_base_params, ref, rtol=1e-9, atol=1e-9)


def test_batch_plan_equals_single_calls(model):
    """BatchPlan (fixed buffers, one C loop) gives the checked single call's numbers bit for bit, also when
    the plan is re-run on new inputs."""
    m = model
    f = m.functions["regressor"]
    plan = f.plan(7)
    for seed in (3, 4):
        q, qd, qdd, _, _ = _batch_states(m, k=7, seed=seed)
        plan.inputs[0][:], plan.inputs[1][:], plan.inputs[2][:] = q, qd, qdd
        plan.run()
        for k in range(7):
            assert np.array_equal(plan.outputs[0][k], m.regressor(q[k], qd[k], qdd[k]))


def test_bound_call_reads_and_writes_the_callers_arrays(model):
    """f.bind(*xs, out=...): C reads the caller's arrays as they are at each call and writes its out arrays
    (zero copies); results equal the checked call bit for bit; a wrong layout is refused naming the argument."""
    rng = np.random.default_rng(5)
    for name in ("regressor", "regressor_sl", "inverse_dynamics", "momentum"):
        f = model.functions[name]
        xs = [rng.uniform(-1, 1, r * c) for r, c in f.in_shapes]
        outs = [np.zeros((r, c), order="F") if c > 1 else np.zeros(r) for r, c in f.out_shapes]
        b = f.bind(*xs, out=outs[0] if len(outs) == 1 else tuple(outs))
        for _ in range(3):
            for x in xs:
                x[:] = rng.uniform(-1, 1, x.size)            # the caller updates its own arrays in place
            b()
            ref = f(*xs)
            ref = (ref,) if len(outs) == 1 else ref
            for o, want in zip(outs, ref):
                assert np.array_equal(o, want), name
            for o in outs:
                o[...] = np.nan
            assert b.raw() == 0                                  # the bare C entry: status, same outputs
            for o, want in zip(outs, ref):
                assert np.array_equal(o, want), name
    f = model.functions["regressor"]
    xs = [np.zeros(model.n) for _ in range(3)]
    with pytest.raises(ValueError, match="'qd'"):
        f.bind(xs[0], np.zeros(model.n, np.float32), xs[2], out=np.zeros((model.n, model.p_b), order="F"))
    with pytest.raises(ValueError, match="out 'Y'"):
        f.bind(*xs, out=np.zeros((model.n, model.p_b)))      # C-ordered matrix: C would write it transposed


@pytest.mark.parametrize("threads", [2, 3, 7, 64])
def test_threaded_batch_equals_single_thread(model, threads):
    """The batch split over threads: every output the one-thread loop's bit for bit, with chunks of uneven
    length (12 states over 7 threads), more threads than states, and a broadcast argument."""
    m = model
    q, qd, qdd, v, w = _batch_states(m)
    a = m.nominal_base_params * np.linspace(0.5, 1.5, m.p_b)
    for name, xs in (("regressor_sl", (q, qd, v, w)), ("momentum", (q, qd, a)), ("H", (q, a)),
                     ("inverse_dynamics", (q, qd, qdd, a))):
        f = m.functions[name]
        one = f.batch(*xs, threads=1)
        many = f.batch(*xs, threads=threads)
        for x, y in zip(one if isinstance(one, tuple) else (one,), many if isinstance(many, tuple) else (many,)):
            assert x.shape == y.shape
            np.testing.assert_array_equal(x, y)
    # into the caller's arrays
    f = m.functions["momentum"]
    out = (np.full((len(q), m.n), np.nan), np.full((len(q), m.n), np.nan))
    assert f.batch(q, qd, a, out=out, threads=threads) is out
    np.testing.assert_array_equal(out[0], f.batch(q, qd, a, threads=1)[0])
    np.testing.assert_array_equal(out[1], f.batch(q, qd, a, threads=1)[1])


def test_batch_thread_count(monkeypatch, model):
    from armguard.runtime.model.cfunction import batch_threads

    monkeypatch.delenv("ARMGUARD_THREADS", raising=False)
    assert batch_threads() == 1
    monkeypatch.setenv("ARMGUARD_THREADS", "3")
    assert batch_threads() == 3
    q, *_ = _batch_states(model, k=5)
    np.testing.assert_array_equal(model.H(q, model.nominal_base_params), model.functions["H"].batch(
        q, model.nominal_base_params, threads=1))
    for bad in ("0", "-1", "two", "1.5"):
        monkeypatch.setenv("ARMGUARD_THREADS", bad)
        with pytest.raises(ValueError, match="ARMGUARD_THREADS"):
            batch_threads()


def test_threads_argument_refused(model):
    f = model.functions["H"]
    q, *_ = _batch_states(model, k=3)
    for bad in (0, -2, 1.5, True, "2"):
        with pytest.raises(ValueError, match="threads must be a positive integer"):
            f.batch(q, model.nominal_base_params, threads=bad)


@pytest.mark.parametrize("robot", ["arm3", "puma560", "ur5", "panda"])
def test_pinocchio_references_every_arm(robot):
    """Pinocchio (built from the same DH spec, its own algorithms) as the independent reference on every
    multi-joint arm: the Slotine-Li torque Y_SL a (3-call construction), the inverse dynamics (rnea plus the
    friction), and De Luca's momentum terms p = H qd (crba) and beta = G + f - C^T qd (computeCoriolisMatrix,
    computeGeneralizedGravity)."""
    pin = pytest.importorskip("pinocchio")
    from armguard.derive.regressor import COULOMB_VELOCITY
    from armguard.runtime.bench.kernels import _pinocchio_sl, pinocchio_model

    m = load_model(robot)
    pm = pinocchio_model(m.spec)
    data = pm.createData()
    pi = np.concatenate([np.r_[np.asarray(pm.inertias[i + 1].toDynamicParameters()), lk.Fv, lk.Fc]
                         for i, lk in enumerate(m.spec.links)])
    Fv = np.array([lk.Fv for lk in m.spec.links])
    Fc = np.array([lk.Fc for lk in m.spec.links])
    a = m.nominal_base_params
    out = np.zeros((m.n, 12 * m.n))
    for q, qd, qdd, v, w in states(m.spec, k=6, seed=11):
        fric = Fv * qd + Fc * np.tanh(qd / COULOMB_VELOCITY)
        scale = 1.0 + float(np.abs(m.inverse_dynamics(q, qd, qdd, a)).max())
        ref = _pinocchio_sl(pin, pm, data, q, qd, v, w, out) @ pi
        np.testing.assert_allclose(m.regressor_sl(q, qd, v, w) @ a, ref, rtol=0, atol=1e-9 * scale)
        tau = np.array(pin.rnea(pm, data, q, qd, qdd)) + fric
        np.testing.assert_allclose(m.inverse_dynamics(q, qd, qdd, a), tau, rtol=0, atol=1e-9 * scale)
        p, beta = m.functions["momentum"](q, qd, a)
        M = np.array(pin.crba(pm, data, q))
        M = np.triu(M) + np.triu(M, 1).T
        Cm = np.array(pin.computeCoriolisMatrix(pm, data, q, qd))
        g = np.array(pin.computeGeneralizedGravity(pm, data, q))
        np.testing.assert_allclose(p, M @ qd, rtol=0, atol=1e-9 * scale)
        np.testing.assert_allclose(beta, g + fric - Cm.T @ qd, rtol=0, atol=1e-9 * scale)
