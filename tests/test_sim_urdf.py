"""The generated URDF: well-formed, and its PyBullet dynamics equal the spec's (two independent oracles)."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pybullet as p
import pybullet_data
import pytest

from armguard.derive.spec import ROBOTS_DIR, load_spec
from armguard.sim import reference
from armguard.sim.kinematics import forward_kinematics, matrix_from_quat
from armguard.sim.urdf import cli, main, urdf_string, write_urdf

ROBOTS = sorted(path.stem for path in ROBOTS_DIR.glob("*.toml"))
N_STATES = 20


def _load(spec, tmp_path, **kwargs):
    path = write_urdf(spec, tmp_path / f"{spec.name}.urdf", **kwargs)
    cid = p.connect(p.DIRECT)
    body = p.loadURDF(str(path), useFixedBase=True, flags=p.URDF_USE_INERTIA_FROM_FILE, physicsClientId=cid)
    p.setGravity(*spec.gravity, physicsClientId=cid)
    return cid, body


def _states(spec, seed):
    rng = np.random.default_rng(seed)
    lim = spec.limits()
    for _ in range(N_STATES):
        q = rng.uniform(lim["q_min"], lim["q_max"])
        qd = rng.uniform(-lim["qd_max"], lim["qd_max"])
        qdd = rng.uniform(-5.0, 5.0, spec.n)
        yield q, qd, qdd


def _pb_id(cid, body, q, qd, qdd):
    return np.array(p.calculateInverseDynamics(body, q.tolist(), qd.tolist(), qdd.tolist(), physicsClientId=cid))


def _runtime_model(robot):
    from armguard.runtime import load_model

    return load_model(robot)


def test_robots_found():
    assert {"planar2", "arm3"} <= set(ROBOTS)


@pytest.mark.parametrize("robot", ROBOTS)
def test_urdf_well_formed(robot, tmp_path):
    spec = load_spec(robot)
    root = ET.fromstring(urdf_string(spec))
    assert root.tag == "robot" and root.get("name") == spec.name
    joints = [j for j in root.findall("joint") if j.get("type") != "fixed"]
    assert [j.get("name") for j in joints] == [f"joint{i}" for i in range(1, spec.n + 1)]
    for link in root.findall("link")[1:]:
        assert link.find("collision/geometry") is not None and link.find("visual/geometry") is not None
    path = write_urdf(spec, tmp_path / "x" / "r.urdf")
    assert path.read_text() == urdf_string(spec)
    assert not [f for f in path.parent.iterdir() if f.name != "r.urdf"]  # no temp files left


@pytest.mark.parametrize("robot", ROBOTS)
def test_inverse_dynamics_matches_numpy_rnea(robot, tmp_path):
    """Independent oracle: a world-frame Newton-Euler written straight from the DH rows."""
    spec = load_spec(robot)
    cid, body = _load(spec, tmp_path)
    try:
        worst = 0.0
        for q, qd, qdd in _states(spec, 1):
            ref = reference.inverse_dynamics(spec, q, qd, qdd)
            got = _pb_id(cid, body, q, qd, qdd)
            worst = max(worst, np.max(np.abs(got - ref)) / max(1.0, np.max(np.abs(ref))))
        assert worst < 1e-9, worst
    finally:
        p.disconnect(cid)


@pytest.mark.parametrize("robot", ROBOTS)
def test_inverse_dynamics_matches_runtime(robot, tmp_path):
    spec = load_spec(robot)
    model = _runtime_model(robot)
    cid, body = _load(spec, tmp_path)
    try:
        for q, qd, qdd in _states(spec, 2):
            ref = np.asarray(model.inverse_dynamics(q, qd, qdd, friction=False))
            got = _pb_id(cid, body, q, qd, qdd)
            np.testing.assert_allclose(got, ref, rtol=1e-6, atol=1e-6 * max(1.0, np.max(np.abs(ref))))
    finally:
        p.disconnect(cid)


def test_panda_frames_match_stock_urdf():
    """The panda spec's DH frames 1..7 are the link frames of pybullet_data's franka_panda/panda.urdf."""
    spec = load_spec("panda")
    cid = p.connect(p.DIRECT)
    try:
        body = p.loadURDF(pybullet_data.getDataPath() + "/franka_panda/panda.urdf", useFixedBase=True,
                          physicsClientId=cid)
        rng = np.random.default_rng(3)
        lim = spec.limits()
        for _ in range(N_STATES):
            q = rng.uniform(lim["q_min"], lim["q_max"])
            for j in range(7):
                p.resetJointState(body, j, q[j], physicsClientId=cid)
            frames = forward_kinematics(spec, q)
            for j in range(7):
                st = p.getLinkState(body, j, computeForwardKinematics=True, physicsClientId=cid)
                np.testing.assert_allclose(frames[j + 1][:3, 3], st[4], atol=1e-6)
                np.testing.assert_allclose(frames[j + 1][:3, :3], matrix_from_quat(st[5]), atol=1e-6)
    finally:
        p.disconnect(cid)


def test_cli_writes_file_and_stdout(tmp_path, capsys):
    out = tmp_path / "arm3.urdf"
    assert cli("arm3", str(out)) == 0
    text = out.read_text()
    assert text == urdf_string(load_spec("arm3"), joint_limits=True, friction=True)
    joint1 = text.split('<joint name="joint1"')[1].split("</joint>")[0]
    assert 'type="revolute"' in joint1 and "velocity=" in joint1 and "effort=" in joint1   # the spec's limits
    assert 'damping="0"' not in joint1                                                   # and its friction
    assert main(["planar2"]) == 0
    assert "<robot name=\"planar2\">" in capsys.readouterr().out
