"""URDF import (derive/urdf/to_spec.py): kinematics and dynamics against Pinocchio on the same URDF, and the traps.

The arms are example-robot-data's URDFs (pip package `example-robot-data`, in the compare extra). Each arm is
imported and derived once into the user cache (armguard.runtime.model.urdf_model.ensure_derived), so a second
session reuses it.
Pinocchio reads the same file (pin.buildModelFromUrdf); joints that the spec does not have (grippers below the
tip) are locked at q = 0 with pin.buildReducedModel, which merges their bodies as the import does.
"""

import math
from pathlib import Path

import numpy as np
import pytest

from armguard.cli import main
from armguard.derive.spec import SpecError, load_spec
from armguard.derive.urdf.to_spec import import_urdf
from armguard.derive.urdf.tree import URDFError
from armguard.runtime.bench.urdf_check import (
    ARMS,
    dynamics_errors,
    kinematics_errors,
    pin_model,
    robots_dir,
    world_frames,
)
from armguard.runtime.model.urdf_model import ensure_derived

pin = pytest.importorskip("pinocchio")
pytest.importorskip("urdf_parser_py")
# derived and compared in dynamics (all ARMS in kinematics); the 7-DoF ones take 40-50 s each to derive and
# compile on a cold cache (a loaded 2-core host), so they are left out of `make test-fast`
SLOW = pytest.mark.slow
DYNAMICS = [pytest.param("panda", marks=SLOW), "ur5", "kinova", pytest.param("xarm7", marks=SLOW)]


@pytest.fixture(scope="module")
def erd():
    d = robots_dir()
    if d is None:
        pytest.skip("example-robot-data is not installed (pip install 'armguard[compare]')")
    return d


def _spec(erd, arm, tmp_path):
    f, tip = ARMS[arm]
    imp = import_urdf(erd / f, tip=tip)
    out = tmp_path / f"{arm}.toml"
    out.write_text(imp.text)
    return erd / f, load_spec(out), imp


@pytest.mark.parametrize("arm", list(ARMS))
def test_kinematics_and_bodies_agree_with_pinocchio(erd, arm, tmp_path):
    """Per joint: axis direction and a point on it, COM position (m) and mass (kg) match Pinocchio's to 1e-12."""
    urdf, spec, imp = _spec(erd, arm, tmp_path)
    assert imp.check < 1e-12
    worst = kinematics_errors(urdf, spec)
    assert max(worst.values()) < 1e-12, worst


@pytest.fixture(scope="module", params=DYNAMICS)
def derived(request, erd):
    from armguard.runtime import load_model

    f, tip = ARMS[request.param]
    model = load_model(ensure_derived(erd / f, tip=tip))
    return erd / f, model


def test_dynamics_agree_with_pinocchio(derived):
    """H, C qd, G and inverse dynamics (N m) against crba, computeCoriolisMatrix, computeGeneralizedGravity and
    rnea at random states: <= 1e-9."""
    urdf, m = derived
    worst = dynamics_errors(urdf, m)
    print(f"{m.name}: max |armguard - pinocchio| {worst}")
    assert max(worst.values()) <= 1e-9, worst


def test_limits_friction_and_sources_are_kept(erd, tmp_path):
    urdf, spec, _ = _spec(erd, "xarm7", tmp_path)
    lk = spec.links[1]                         # joint2: <limit -2.059 2.0944 3.14 50>, <dynamics 10 1>
    assert (lk.q_min, lk.q_max, lk.qd_max, lk.tau_max, lk.Fv, lk.Fc) == (-2.059, 2.0944, 3.14, 50.0, 10.0, 1.0)
    assert spec.links[0].q_max == pytest.approx(2 * math.pi)
    assert all("xarm7.urdf" in spec.sources[k] for k in ("dh", "inertial", "friction", "limits"))
    assert "joint2" in lk.source and "link2" in lk.source
    _, kin, _ = _spec(erd, "kinova", tmp_path)
    assert kin.links[0].q_min == -2 * math.pi       # continuous: +-2 pi recorded


# --- small URDFs for the traps ---------------------------------------------------------------------------------

def _link(name, mass=1.0, inertia=(0.01, 0.01, 0.01), com="0 0 0.1"):
    ixx, iyy, izz = inertia
    return (f'<link name="{name}"><inertial><origin xyz="{com}" rpy="0 0 0"/><mass value="{mass}"/>'
            f'<inertia ixx="{ixx}" iyy="{iyy}" izz="{izz}" ixy="0" ixz="0" iyz="0"/></inertial></link>')


def _joint(name, parent, child, kind="revolute", xyz="0 0 0.3", rpy="0 0 0", axis="0 0 1", lim="-2.9 2.9"):
    lo, hi = lim.split()
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="{axis}"/>'
            f'<limit lower="{lo}" upper="{hi}" velocity="2.0" effort="50"/><dynamics damping="0.5" friction="0.2"/>'
            '</joint>')


def _urdf(tmp_path, body, name="two"):
    p = tmp_path / f"{name}.urdf"
    p.write_text(f'<?xml version="1.0"?>\n<robot name="{name}">{body}</robot>\n')
    return p


def _two_link(tmp_path, rpy2="1.571 0 0", lim="-2.9 2.9", inertia2=(0.01, 0.01, 0.01), mass2=1.0):
    return _urdf(tmp_path, _link("base") + _link("l1") + _link("l2", mass=mass2, inertia=inertia2)
                 + _joint("j1", "base", "l1") + _joint("j2", "l1", "l2", xyz="0.1 0 0.2", rpy=rpy2, axis="0 1 0",
                                                        lim=lim))


def test_near_quarter_angle_reported_and_snapped_only_when_asked(tmp_path, capsys):
    urdf = _two_link(tmp_path)
    kept = import_urdf(urdf)
    (w,) = kept.warnings
    assert "j2" in w and "1.571" in w and "pi/2 +2.04e-04 rad" in w and "kept" in w
    snapped = import_urdf(urdf, snap=True)
    assert "snapped" in snapped.warnings[0]
    out = tmp_path / "snapped.toml"
    assert main(["import", str(urdf), "--out", str(out), "--snap"]) == 0
    assert "1.571" in capsys.readouterr().err
    spec = load_spec(out)
    # roll pi/2 turns axis y of joint 2 onto z: exactly parallel to joint 1 once snapped, 2.04e-4 rad off as written
    assert spec.links[1].alpha == 0.0
    (tmp_path / "kept.toml").write_text(kept.text)
    raw = load_spec(tmp_path / "kept.toml")
    assert abs(raw.links[1].alpha) == pytest.approx(1.571 - math.pi / 2, rel=1e-9)
    # the literal spec agrees with Pinocchio on the literal URDF
    pm = pin_model(urdf, raw)
    pd = pm.createData()
    q = np.array([0.4, -1.1])
    pin.forwardKinematics(pm, pd, q)
    c = world_frames(raw, q)[1]
    assert abs(c[:3, :3] @ np.array(raw.links[1].com) + c[:3, 3] - pd.oMi[2].act(pm.inertias[2].lever)).max() < 1e-12


def test_two_pi_limits_accepted(tmp_path):
    spec_text = import_urdf(_two_link(tmp_path, lim="-6.2832 6.2832")).text
    (tmp_path / "s.toml").write_text(spec_text)
    assert load_spec(tmp_path / "s.toml").links[1].q_max == 6.2832


@pytest.mark.parametrize("inertia,words", [((1e-300, 1e-300, 1e-300), "floor"),
                                           ((0.01, 0.01, 0.05), "triangle")])
def test_unphysical_inertia_refused(tmp_path, capsys, inertia, words):
    urdf = _two_link(tmp_path, inertia2=inertia)
    with pytest.raises(SpecError) as e:
        import_urdf(urdf)
    assert str(urdf) in str(e.value) and "link[2].inertia" in e.value.field and "j2" in e.value.field
    assert words in str(e.value)
    out = tmp_path / "x.toml"
    assert main(["import", str(urdf), "--out", str(out)]) == 2
    assert words in capsys.readouterr().err and not out.exists()


def test_negative_mass_and_non_finite_origin_refused(tmp_path):
    with pytest.raises(URDFError, match="l2.*mass"):
        import_urdf(_two_link(tmp_path, mass2=-1.0))
    with pytest.raises(URDFError) as e:
        import_urdf(_two_link(tmp_path, rpy2="nan 0 0"))
    assert e.value.field == "joint 'j2' origin rpy" and "finite" in str(e.value)


def test_names_cannot_break_the_toml(tmp_path):
    """A link name with a newline (&#10; in XML) stays inside its comment or string."""
    body = _link("base") + _link("l1&#10;evil = 1") + _joint("j1", "base", "l1&#10;evil = 1")
    imp = import_urdf(_urdf(tmp_path, body, "inj"))
    (tmp_path / "inj.toml").write_text(imp.text)
    assert load_spec(tmp_path / "inj.toml").n == 1


def test_prismatic_and_branching_refused(tmp_path):
    body = _link("base") + _link("l1") + _link("l2") + _joint("j1", "base", "l1")
    pris = _urdf(tmp_path, body + _joint("slide", "l1", "l2", kind="prismatic"), "pris")
    with pytest.raises(URDFError) as e:
        import_urdf(pris)
    assert e.value.field == "joint 'slide'" and "prismatic" in str(e.value)
    tree = _urdf(tmp_path, body + _link("l3") + _joint("j2", "l1", "l2") + _joint("j3", "l1", "l3"), "tree")
    with pytest.raises(URDFError) as e:
        import_urdf(tree)
    assert e.value.field == "link 'l1'" and "branches" in str(e.value) and "--tip" in str(e.value)
    assert main(["import", str(tree), "--out", str(tmp_path / "t.toml")]) == 2
    # a moving joint branching off a moving link above the tip is not locked silently
    with pytest.raises(URDFError, match="branches off the moving link 'l1'"):
        import_urdf(tree, tip="l2")
    # below the tip it is a tool: locked at q = 0 and merged (mass adds up)
    imp = import_urdf(tree, tip="l1")
    assert any("j2" in w and "locked" in w for w in imp.warnings)
    (tmp_path / "t1.toml").write_text(imp.text)
    assert load_spec(tmp_path / "t1.toml").links[0].mass == pytest.approx(3.0)


def test_base_and_tip_select_a_sub_chain(erd, tmp_path):
    """UR5 from upper_arm_link (pitched by pi/2: gravity is not along its z) to wrist_2_link: 3 joints; the pan
    and lift joints above the base and wrist_3 below the tip locked at 0. Dynamics and kinematics match
    Pinocchio's model with the same joints locked."""
    from armguard.runtime import load_model

    urdf = erd / ARMS["ur5"][0]
    imp = import_urdf(urdf, base="upper_arm_link", tip="wrist_2_link")
    assert any("above the base" in w and "shoulder_lift_joint" in w and "shoulder_pan_joint" in w
               for w in imp.warnings)
    assert any("wrist_3_joint" in w and "locked" in w for w in imp.warnings)
    m = load_model(ensure_derived(urdf, base="upper_arm_link", tip="wrist_2_link"))
    assert [lk.name for lk in m.spec.links] == ["elbow_joint", "wrist_1_joint", "wrist_2_joint"]
    assert abs(m.spec.gravity[2]) < 9.8                 # gravity in DH frame 0 is not along its z
    pm = pin_model(urdf, m.spec)
    pd = pm.createData()
    pin.framesForwardKinematics(pm, pd, pin.neutral(pm))
    T_base = pd.oMf[pm.getFrameId("upper_arm_link")].homogeneous
    assert max(kinematics_errors(urdf, m.spec, T_base=T_base).values()) < 1e-12
    rng = np.random.default_rng(5)
    for _ in range(5):
        q, qd, qdd = rng.uniform(-2, 2, (3, 3))
        pin.forwardKinematics(pm, pd, q)
        for i, T in enumerate(world_frames(m.spec, q, T_base)):
            c = T[:3, :3] @ np.array(m.spec.links[i].com) + T[:3, 3]
            assert abs(c - pd.oMi[i + 1].act(pm.inertias[i + 1].lever)).max() < 1e-12
        assert abs(m.inverse_dynamics(q, qd, qdd, friction=False) - pin.rnea(pm, pd, q, qd, qdd)).max() < 1e-9
        assert abs(m.G(q) - pin.computeGeneralizedGravity(pm, pd, q)).max() < 1e-9


def test_urdf_path_is_a_robot(tmp_path, monkeypatch, capsys):
    """load_spec / load_model / the CLI take a .urdf wherever a robot is named (imported into the cache)."""
    from armguard.runtime import load_model

    monkeypatch.setenv("ARMGUARD_CACHE", str(tmp_path / "cache"))
    urdf = _two_link(tmp_path, rpy2="1.5707963267948966 0 0")
    spec = load_spec(urdf)
    assert spec.n == 2 and Path(spec.path).is_relative_to(tmp_path / "cache")
    m = load_model(str(urdf))
    pm = pin_model(urdf, m.spec)
    pd = pm.createData()
    q, qd, qdd = np.array([0.3, -0.7]), np.array([1.0, 0.5]), np.array([-0.2, 0.9])
    assert abs(m.inverse_dynamics(q, qd, qdd, friction=False) - pin.rnea(pm, pd, q, qd, qdd)).max() < 1e-9
    assert main(["summary", str(urdf)]) == 0
    cap = capsys.readouterr()
    assert "two: n = 2" in cap.out + cap.err


def test_armguards_own_urdf_imports_back_to_its_spec(tmp_path):
    """`armguard urdf` output (PyBullet capsules for geometry, limits and friction in the joints) imports: geometry
    is not the importer's business, and masses, friction and limits come back as the spec states them."""
    from armguard.derive.spec import load_spec
    from armguard.sim.urdf import urdf_string

    spec = load_spec("arm3")
    text = urdf_string(spec, joint_limits=True, friction=True)
    assert "capsule" in text
    (tmp_path / "arm.urdf").write_text(text)
    imp = import_urdf(tmp_path / "arm.urdf")
    (tmp_path / "arm.toml").write_text(imp.text)
    back = load_spec(tmp_path / "arm.toml")
    assert back.n == spec.n
    for a, b in zip(spec.links, back.links):
        assert b.mass == pytest.approx(a.mass, rel=1e-12)
        assert (b.Fv, b.Fc) == pytest.approx((a.Fv, a.Fc), rel=1e-12)
        assert (b.qd_max, b.tau_max) == pytest.approx((a.qd_max, a.tau_max), rel=1e-12)
