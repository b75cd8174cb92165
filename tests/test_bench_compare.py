"""The headline comparison of `armguard bench report` (runtime/bench/compare.py): the 10 % checks and the
restriction to the cases both runs scored."""

import pytest

from armguard.runtime.bench import compare as C


def _row(strong, n, f90):
    return {"strong": [strong, n], "strong_rate": strong / n, "F90_N": f90}


@pytest.mark.parametrize("new, old, strong_ok, worse", [
    (_row(41, 46, {"3": 52.0}), _row(45, 46, {"3": 50.0}), True, []),          # 89 % >= 0.9 x 98 %; 52 <= 55
    (_row(40, 46, {"3": 52.0}), _row(45, 46, {"3": 50.0}), False, []),         # 87 % < 0.9 x 98 %
    (_row(45, 46, {"2": 120.0, "3": 56.0}), _row(45, 46, {"2": 177.0, "3": 50.0}), True, ["3"]),   # 56 > 55
    (_row(45, 46, {"2": None, "3": 40.0}), _row(45, 46, {"2": 177.0, "3": 44.0}), True, ["2"]),    # lost link 2
    (_row(45, 46, {"1": 30.0}), _row(45, 46, {"1": None}), True, []),          # neither bound: a gain
])
def test_checks(new, old, strong_ok, worse):
    ch = C._checks(new, old)
    assert ch["strong_within"] is strong_ok and ch["f90_worse_links"] == worse


def test_compare_scores_only_the_common_cases(monkeypatch):
    seen = {}

    def fake_headline(records, robot):
        seen.setdefault(robot, []).append(sorted({r.get("run_case", r["case"]) for r in records}))
        return {"adaptive": {"strong_impacts": 2, "strong_detected": 1, "min_detectable_N": {}}}

    import armguard.runtime.bench.results as R
    monkeypatch.setattr(R, "headline", fake_headline)
    def rec(case, run=None):
        return {"robot": "arm3", "case": case, **({"run_case": run} if run else {})}

    new = {"config": {"k_rule": "calibrate"}, "suite": "reduced", "records": [rec("a#0", "a"), rec("a#1", "a"),
                                                                               rec("f")]}
    old = {"config": {}, "suite": "default", "records": [rec("a#0", "a"), rec("b#0", "b"), rec("f"), rec("g")]}
    c = C.compare(new, old)
    assert c["cases"] == 2 and seen["arm3"] == [["a", "f"], ["a", "f"]]
    assert c["rule_new"] == "calibrate" and c["rule_old"] == "margin"
    assert c["robots"]["arm3"]["adaptive"]["checks"]["strong_within"]
    with pytest.raises(ValueError, match="quick"):
        C.compare({**new, "suite": "quick"}, old)
