"""Reference tests against dynamics computed independently of armguard.

- planar2 against the closed-form two-link planar elbow arm of Spong, Hutchinson & Vidyasagar,
  "Robot Modeling and Control" (2006), sec. 7.4.1 (H, Christoffel C, G written out by hand here).
- puma560 against Corke's published Robotics Toolbox values (tests/reference/puma560_corke.py, which
  cites robotics-toolbox-python tests/test_DHRobot.py and says what those numbers include).
"""

import numpy as np

from armguard.runtime import load_model
from reference import puma560_corke as ref
from support import states


def spong_planar2(spec, q, qd):
    (l1, l2), g = [lk.a for lk in spec.links], -spec.gravity[1]
    lc1, lc2 = l1 + spec.links[0].com[0], l2 + spec.links[1].com[0]
    m1, m2 = (lk.mass for lk in spec.links)
    I1, I2 = (lk.inertia[2] for lk in spec.links)
    c2, s2 = np.cos(q[1]), np.sin(q[1])
    H = np.array([[m1 * lc1**2 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * c2) + I1 + I2,
                   m2 * (lc2**2 + l1 * lc2 * c2) + I2],
                  [m2 * (lc2**2 + l1 * lc2 * c2) + I2, m2 * lc2**2 + I2]])
    h = -m2 * l1 * lc2 * s2
    C = np.array([[h * qd[1], h * qd[1] + h * qd[0]], [-h * qd[0], 0.0]])
    G = np.array([(m1 * lc1 + m2 * l1) * g * np.cos(q[0]) + m2 * lc2 * g * np.cos(q[0] + q[1]),
                  m2 * lc2 * g * np.cos(q[0] + q[1])])
    return H, C, G


def test_planar2_closed_form():
    m = load_model("planar2")
    for q, qd, qdd, _, _ in states(m.spec, k=25, seed=7):
        H, C, G = spong_planar2(m.spec, q, qd)
        np.testing.assert_allclose(m.H(q), H, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(m.C(q, qd), C, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(m.G(q), G, rtol=1e-12, atol=1e-12)
        fr = np.array([lk.Fv * v + lk.Fc * np.tanh(v / 0.01) for lk, v in zip(m.spec.links, qd)])
        np.testing.assert_allclose(m.inverse_dynamics(q, qd, qdd), H @ qdd + C @ qd + G + fr, rtol=1e-12)


def _corke_base_params(m):
    """Our spec's full parameters with link 3's inertia put back to Corke's (see the reference file)."""
    full = m.nominal_params.copy()
    names = m.param_names
    spec_i3 = m.spec.links[2].inertia
    for k, key in ((0, "XX3"), (1, "YY3"), (2, "ZZ3")):
        full[names.index(key)] += ref.CORKE_LINK3_INERTIA[k] - spec_i3[k]
    return m.base_params(full)


def test_puma560_against_corke():
    m = load_model("puma560")
    a = _corke_base_params(m)
    q = ref.qn
    # published to 4 decimals
    np.testing.assert_allclose(m.G(q, a), ref.g_corke, atol=1e-4)
    np.testing.assert_allclose(m.H(q, a) + np.diag(ref.ARMATURE), ref.M_corke, atol=1e-4)
    # C is printed to 4 decimals; its product with qd carries ~5e-4 rounding
    np.testing.assert_allclose(m.C(q, ref.qd_coriolis, a) @ ref.qd_coriolis,
                               ref.C_corke @ ref.qd_coriolis, atol=2e-3)
    # full rne with rotor inertia and Corke's asymmetric Coulomb friction added on our side
    qd, qdd = ref.qd_corke, ref.qdd_corke
    tau = m.inverse_dynamics(q, qd, qdd, a, friction=False) + ref.ARMATURE * qdd + ref.corke_friction(qd)
    np.testing.assert_allclose(tau, ref.tau_corke, rtol=1e-5, atol=1e-4)
    for qd, qdd, grav, fext, expected in ref.RNE_CASES:
        if fext is not None or grav != ref.GRAVITY:
            continue
        tau = m.inverse_dynamics(q, qd, qdd, a, friction=False) + ref.ARMATURE * qdd + ref.corke_friction(qd)
        np.testing.assert_allclose(tau, expected, rtol=1e-5, atol=1e-4)


def test_puma560_spec_friction_is_corkes_joint_side():
    """Fv = B G^2 exactly; Fc = |G| (|Tc+| + |Tc-|) / 2 (the symmetric mean of Corke's Coulomb)."""
    m = load_model("puma560")
    Fv = np.array([lk.Fv for lk in m.spec.links])
    Fc = np.array([lk.Fc for lk in m.spec.links])
    np.testing.assert_allclose(Fv, ref.B * ref.G**2, rtol=1e-4)
    np.testing.assert_allclose(Fc, np.abs(ref.G) * np.abs(ref.TC).mean(axis=1), rtol=1e-4)
