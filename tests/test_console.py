"""Console: number rounding, aligned tables, --version, -q/-v through logging."""

from importlib.metadata import version

import pytest

from armguard.cli import main
from armguard.console import LOG, grid_table, kv_table, num, setup_logging


@pytest.mark.parametrize("x, want", [
    (22.00000000000002, "22"), (0.1 + 0.2, "0.3"), (1234.5678, "1235"), (-0.012345678, "-0.01235"),
    (2.5e-7, "2.500e-07"), (3.2e7, "3.200e+07"), (0.0, "0"), (7, "7"), (None, "-"), (True, "yes"),
    (float("nan"), "nan")])
def test_num_rounds_for_reading(x, want):
    assert num(x) == want


def test_kv_table_aligns_values_and_units():
    text = kv_table([("simulated", "20.00", "s"), ("delay after contact", "22.0", "ms"), ("detected", "yes", ""),
                     ("left out", None, "N")], "title")
    lines = text.splitlines()
    assert lines[0] == "title" and len(lines) == 4 and "left out" not in text
    # numbers right-aligned in one column, units after them in one column
    ends = {ln.index(v) + len(v) for ln, v in zip(lines[1:3], ("20.00", "22.0"))}
    assert len(ends) == 1
    assert lines[1].rindex(" s") == lines[2].rindex(" ms")          # equal-width numbers: units line up too
    assert lines[3].split() == ["detected", "yes"] and lines[3].index("yes") == lines[1].index("20.00")


def test_grid_table_columns():
    text = grid_table(["joint", "mu, N m", "name"], [["1", "0.012", "a"], ["2", "-1.5", "long name"]])
    head, rule, r1, r2 = text.splitlines()
    assert rule.replace(" ", "").strip("-") == ""
    assert r1.index("0.012") + 5 == r2.index("-1.5") + 4 == head.index("mu, N m") + 7     # right-aligned numbers
    assert r1.index("a") == r2.index("long name") == head.index("name")                   # left-aligned text
    with pytest.raises(ValueError):
        grid_table(["a", "b"], [["1"]])


def test_run_table_units_and_rounding():
    from armguard.runtime.run_commands import run_table

    s = {"scenario": "cup", "robot": "arm3", "controller": "adaptive", "detector": "residual", "duration_s": 3.5,
         "wall_s": 1.75, "us_per_step": 500.123, "t_contact_s": 1.2, "t_detect_s": 1.222, "detected": True,
         "delay_ms": 22.00000000000002, "peak_contact_force_N": 12.3456, "param_relative_error": 0.012345,
         "residual_sigma_Nm": [0.1234567, 2.0, 0.5], "obstacles": {"cup": {"crushed": False, "peak_force": 12.3456}},
         "fault": None}
    text = run_table(s, "runs/cup")
    assert "22.00000000000002" not in text and "0.1234567" not in text
    for want in ("22.0  ms", "3.50  s", "(2x real time)", "1.23  %", "12.35  N", "yes at 1.222 s", "spared",
                 "[0.123, 2, 0.5]", "runs/cup"):
        assert want in text, want


def test_version_from_package_metadata(capsys):
    with pytest.raises(SystemExit) as e:
        main(["--version"])
    assert e.value.code == 0
    assert capsys.readouterr().out.strip() == f"armguard {version('armguard')}"


def test_quiet_suppresses_info_lines_not_warnings(capsys):
    assert main(["summary", "planar2"]) == 0
    out = capsys.readouterr().out
    assert "planar2: n = 2" in out and "mx1" in out
    for argv in (["-q", "summary", "planar2"], ["summary", "--quiet", "planar2"]):
        assert main(argv) == 0
        assert capsys.readouterr().out == ""
    setup_logging(quiet=True)
    LOG.warning("still shown")
    LOG.debug("hidden")
    got = capsys.readouterr()
    assert got.err == "armguard: warning: still shown\n" and got.out == ""
    setup_logging(verbose=True)
    LOG.debug("debug line")
    assert capsys.readouterr().out == "debug line\n"
    setup_logging()
    with pytest.raises(SystemExit) as e:
        main(["summary", "-q", "-v", "planar2"])
    assert e.value.code == 2
