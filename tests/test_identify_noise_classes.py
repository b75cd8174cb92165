"""`armguard identify`'s two noise classes per joint (runtime/logs/identify.py): the rows where a joint is slow
(|qd_f| < V_SLOW, where stiction holds its friction anywhere in +-Fc) get their own noise variance, estimated
from the fit's residual like the moving rows'. Checked on a synthetic log with a known answer, and on the log
study's Puma 560 log (wrist still in the fitted half), where a single class per joint predicts joint 5 worse
than the nominal spec."""

import numpy as np
import pytest

import armguard.runtime.logs.identify as ident
from armguard.runtime.model import load_model


@pytest.fixture(scope="module")
def planar2():
    return load_model("planar2")


def _stiction_rows(model, a, seconds=60.0, dt=0.0125, stick=2.0, noise=0.02, seed=0):
    """Rows of a planar2 motion that dwells at its reversals (q = A sin^3(w t)): the model's torque on
    parameters a + N(0, noise^2) while moving, + a uniform stiction torque in [-stick, stick] N m on the rows
    where the joint is slow. Returns (Y (M, n, p), tau (M, n), qd (M, n))."""
    rng = np.random.default_rng(seed)
    t = np.arange(int(seconds / dt)) * dt
    amp, w = np.array([0.8, 0.6]), np.array([0.37, 0.53])
    s, co = np.sin(np.outer(t, w)), np.cos(np.outer(t, w))
    q = amp * s**3 + 0.3
    qd = 3 * amp * w * s**2 * co
    qdd = 3 * amp * w**2 * (2 * s * co**2 - s**3)
    Y = np.ascontiguousarray(model.regressor(q, qd, qdd))
    tau = np.einsum("kip,p->ki", Y, a) + rng.normal(0.0, noise, q.shape)
    slow = ident.slow_rows(qd)
    tau = tau + slow * rng.uniform(-stick, stick, q.shape)
    return Y, tau, qd


def test_slow_class_recovers_the_parameters_and_the_noise_levels(planar2):
    """Known answer: parameters 20 % off the nominal spec, 2 N m of stiction on the slow rows. With the slow
    class the fit is several times closer to the answer than with one class per joint, and the classes' RMS
    residuals come out at the generated levels (0.02 N m moving, 2/sqrt(3) N m slow)."""
    a_nom = np.array(planar2.nominal_base_params, float)
    a_true = a_nom * np.random.default_rng(1).uniform(0.8, 1.2, a_nom.shape)
    Y, tau, qd = _stiction_rows(planar2, a_true)
    slow = ident.slow_rows(qd)
    assert 0.1 < slow.mean() < 0.6                      # both classes well populated
    a2, _, _, sd, sig, _ = ident.fit(Y, tau, a_nom, slow=slow)
    a1 = ident.fit(Y, tau, a_nom)[0]

    def err(a):
        return float(np.linalg.norm(a - a_true) / np.linalg.norm(a_true))

    print(f"relative parameter error: two classes {err(a2):.4f}, one class {err(a1):.4f}")
    assert err(a2) < 0.25 * err(a1), (err(a2), err(a1))
    assert np.allclose(sig[0], 0.02, rtol=0.25), sig
    assert np.allclose(sig[1], 2.0 / np.sqrt(3.0), rtol=0.15), sig
    assert sd.shape == tau.shape and np.all(sd > 0)


def test_class_sigma_merges_a_small_class():
    """A class with fewer than MIN_CLASS_ROWS rows takes its joint's overall RMS; an empty class is NaN."""
    e = np.column_stack([np.r_[np.full(5, 3.0), np.full(95, 1.0)], np.ones(100)])
    slow = np.zeros((100, 2), bool)
    slow[:5, 0] = True
    sd, sig = ident.class_sigma(e, slow)
    whole = np.sqrt(np.mean(e[:, 0] ** 2))
    assert np.allclose(sd[:5, 0], whole) and np.allclose(sig[1, 0], whole)
    assert np.allclose(sd[5:, 0], 1.0) and np.isnan(sig[1, 1]) and np.allclose(sig[0, 1], 1.0)


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_puma560_wrist_beats_the_nominal_spec_only_with_the_slow_class(monkeypatch):
    """The log study's Puma 560 identification log (40 s, joint 6 still for the first 55 %, degraded at 100 Hz
    and 1 kHz), `identify --holdout 0.5`: every excited joint beats the nominal spec on the held-out half. With
    one noise class per joint (V_SLOW = 0) joint 5 is predicted worse than the nominal spec at both rates."""
    from armguard.runtime.logs.degrade import degrade_real, simulated_log

    model = load_model("puma560")
    base, _ = simulated_log("puma560", 40.0, 0, still_joint=6, still_until=0.55, model=model)
    for rate in (100.0, 1000.0):
        log = degrade_real(base, model.spec, rate, seed=10)
        r = ident.identify_log(log, model, holdout=0.5)
        ratio = np.array(r["validation_rms_Nm"]) / np.array(r["nominal_rms_Nm"])
        monkeypatch.setattr(ident, "V_SLOW", 0.0)
        one = ident.identify_log(log, model, holdout=0.5)
        monkeypatch.undo()
        ratio1 = np.array(one["validation_rms_Nm"]) / np.array(one["nominal_rms_Nm"])
        print(f"{rate:.0f} Hz held-out / nominal RMS: two classes {np.round(ratio, 3)}, "
              f"one class {np.round(ratio1, 3)}")
        mov, slo = np.array(r["noise_sigma_moving_Nm"][:5]), np.array(r["noise_sigma_slow_Nm"][:5])
        print(f"  fit residual of joints 1-5, N m: moving {np.round(mov, 3)}, slow {np.round(slo, 3)}")
        assert np.all(slo > 1.5 * mov) and np.max(slo / mov) > 5, (mov, slo)   # stiction: the slow rows are noisy
        assert r["excitation"]["unexcited_joints"] == [6] and r["verdict"] == "ok"
        assert np.all(ratio[:5] < 0.95) and ratio[5] == pytest.approx(1.0)
        assert ratio1[4] > 1.0, ratio1
