"""Log reading: column names (new and old), optional desired derivatives per segment, out-of-order stamps,
extra (label) columns, the segment rule."""

import numpy as np
import pytest

from armguard.cli import main
from armguard.errors import InputError
from armguard.runtime.logs.io import RobotLog, read_log, write_log
from armguard.runtime.logs.signals import GAP_MIN_S, derivative, gap_limit, segments


def _csv(path, cols):
    names = list(cols)
    data = np.column_stack([cols[k] for k in names])
    np.savetxt(path, data, delimiter=",", header=",".join(names), comments="", fmt="%.17g")
    return path


def _sine_log(t, w=(0.7, 1.3)):
    w = np.asarray(w)
    q = 0.4 * np.sin(np.outer(t, w))
    qd = 0.4 * w * np.cos(np.outer(t, w))
    qdd = -0.4 * w**2 * np.sin(np.outer(t, w))
    return q, qd, qdd


def test_new_and_old_desired_names_read_the_same(tmp_path):
    t = np.arange(2000) * 1e-3
    q, qd, qdd = _sine_log(t)
    base = {"t": t, "q1": q[:, 0], "q2": q[:, 1], "tau1": 0 * t, "tau2": 0 * t}
    new = {**base, **{f"q_des{i + 1}": q[:, i] for i in range(2)}, **{f"qd_des{i + 1}": qd[:, i] for i in range(2)},
           **{f"qdd_des{i + 1}": qdd[:, i] for i in range(2)}}
    old = {**base, **{f"qdes{i + 1}": q[:, i] for i in range(2)}, **{f"qddes{i + 1}": qd[:, i] for i in range(2)},
           **{f"qdddes{i + 1}": qdd[:, i] for i in range(2)}}
    a, b = read_log(_csv(tmp_path / "new.csv", new)), read_log(_csv(tmp_path / "old.csv", old))
    for g in ("q_des", "qd_des", "qdd_des"):
        np.testing.assert_array_equal(getattr(a, g), getattr(b, g))
    np.testing.assert_array_equal(b.qd_des, qd)              # the old `qddes` is the desired velocity
    assert a.derived == () and b.derived == ()
    # written back with the new names only
    back = write_log(tmp_path / "back.csv", b)
    header = back.read_text().splitlines()[0].split(",")
    assert "qd_des1" in header and "qdd_des1" in header and not any(h.startswith("qddes") for h in header)
    with pytest.raises(InputError, match="name the same quantity"):
        read_log(_csv(tmp_path / "both.csv", {**new, "qdes1": q[:, 0], "qdes2": q[:, 1]}))


def test_desired_acceleration_optional_differentiated_per_segment(tmp_path):
    """qdd_des (and qd_des) differentiated from the desired trajectory when absent; against the closed form,
    and never across a gap: the desired position jumps by 1 rad over a 0.5 s gap without a spike."""
    t = np.arange(3000) * 1e-3
    t[1500:] += 0.5                                  # a gap
    q, qd, qdd = _sine_log(t)
    q[1500:] += 1.0                                  # the trajectory restarts elsewhere after the gap
    cols = {"t": t, "q1": q[:, 0], "q2": q[:, 1], "tau1": 0 * t, "tau2": 0 * t,
            "q_des1": q[:, 0], "q_des2": q[:, 1], "qd_des1": qd[:, 0], "qd_des2": qd[:, 1]}
    log = read_log(_csv(tmp_path / "a.csv", cols))
    assert log.has_desired and log.derived == ("qdd_des",)
    inner = np.r_[5:1495, 1505:2995]
    np.testing.assert_allclose(log.qdd_des[inner], qdd[inner], atol=2e-5)
    del cols["qd_des1"], cols["qd_des2"]
    log = read_log(_csv(tmp_path / "b.csv", cols))
    assert log.derived == ("qd_des", "qdd_des")
    np.testing.assert_allclose(log.qd_des[inner], qd[inner], atol=1e-6)
    assert np.abs(log.qd_des).max() < 1.0 and np.abs(log.qdd_des).max() < 1.0   # no 1 rad / 0.5 s ramp, no spike
    # the estimated velocity restarts per segment too
    del cols["q_des1"], cols["q_des2"]
    log = read_log(_csv(tmp_path / "c.csv", cols))
    assert log.qd_estimated and np.abs(log.qd[inner]).max() < 0.6


def test_out_of_order_stamps_refused_naming_the_sample(tmp_path, capsys):
    t = np.arange(100) * 1e-2
    t[40], t[41] = t[41], t[40]
    q, _, _ = _sine_log(t)
    path = _csv(tmp_path / "x.csv", {"t": t, "q1": q[:, 0], "q2": q[:, 1], "tau1": 0 * t, "tau2": 0 * t})
    with pytest.raises(InputError, match=r"sample 41 \(0-based; CSV line 43\)"):
        read_log(path)
    assert main(["replay", str(path), "--robot", "planar2", "--out", str(tmp_path / "o")]) == 2
    assert "sample 41" in capsys.readouterr().err and not (tmp_path / "o").exists()


def test_extra_columns_kept_and_the_segment_rule():
    # steps of 10 ms, one of 25 ms (two dropped rows: inside a segment), one of 45 ms (> 3 x 10 ms: a gap)
    t = np.r_[np.arange(100) * 0.01, 1.015 + np.arange(50) * 0.01, 1.555 + np.arange(10) * 0.01]
    assert gap_limit(t) == pytest.approx(0.03)
    assert segments(t) == [(0, 150), (150, 160)]
    assert gap_limit(np.arange(10) * 1e-3) == GAP_MIN_S          # 1 kHz: holes up to 10 ms stay inside
    log = RobotLog(t=t, q=np.zeros((len(t), 2)), qd=np.zeros((len(t), 2)), tau=np.zeros((len(t), 2)),
                   extra={"collision": (t > 0.5).astype(float)})
    sub = log.select(t < 1.2)
    assert set(sub.extra) == {"collision"} and len(sub.extra["collision"]) == len(sub.t)
    d = derivative(t, np.column_stack([t, t]))
    np.testing.assert_allclose(d, 1.0, atol=1e-9)


def test_a_simulated_runs_log_carries_its_contact_label():
    """run_log: a 0/1 `contact` column from the contact force read back from PyBullet (a label, not an input)."""
    from types import SimpleNamespace

    from armguard.runtime.logs.io import run_log

    N, n = 6, 2
    L = {"t_meas": np.r_[np.arange(5) * 1e-3, np.nan], "q_meas": np.zeros((N, n)), "qd_meas": np.zeros((N, n)),
         "tau_mon": np.zeros((N, n)), "q_des": np.zeros((N, n)), "qd_des": np.zeros((N, n)),
         "qdd_des": np.zeros((N, n)), "tau_d": np.zeros((N, n)),
         "contact_force": np.array([[0.0, 0.0], [0.0, 0.0], [0.0, 3.0], [1.0, 0.0], [0.0, 0.0]])}
    log = run_log(SimpleNamespace(log=L, t=np.arange(5) * 1e-3, scenario="s"))
    assert log.extra["contact"].tolist() == [0.0, 0.0, 1.0, 1.0, 0.0]
    assert "contact" in log.columns()
