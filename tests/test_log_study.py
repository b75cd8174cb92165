"""The log study's claims on one arm (runtime/logs/study.py; the table for every arm is in docs/logs.md):
a degraded 1 kHz arm3 log whose fitted half never moves joint 3, and a monitoring log with labelled contacts."""

import pytest

from armguard.runtime.logs.study import joints_table, study, table


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_arm3_identify_and_replay_through_gaps(tmp_path):
    r = study("arm3", 1000.0, seconds=40.0, seed=0, workdir=tmp_path)
    # identify: joint 3 unexcited and held at nominal (never worse); the excited joints beat the nominal spec
    assert r["identify_exit"] == 0 and r["unexcited"] == [3]
    assert r["excited_ratio_max"] < 0.97 and r["other_ratio_max"] <= 1.02
    assert r["identify_full_exit"] == 0 and max(r["full_val_over_nom"]) < 0.95
    # replay: through 5 gaps (20 ms .. 0.8 s) without a fault or a false alarm; the contacts scored by label
    lab = r["labelled"]
    assert r["fault"] is None and r["gaps"] >= 3 and r["segments"] == r["gaps"] + 1
    assert r["false_alarms"] == 0 and lab["false_alarms"] == 0
    assert lab["collisions"] == 6 and lab["detected"] >= 3
    assert "arm3" in table([r]) and "joint 3: identified / nominal" in joints_table([r])
