"""Docs checked from the code: the scenario field table against the schema, summary.json's fields in
the README, no committed file that .gitignore ignores."""

import re
import subprocess
from types import SimpleNamespace

import numpy as np
import pytest

from armguard.runtime.scenarios.ranges import INTS, RANGES, VEC3
from armguard.runtime.scenarios.scenario import SCHEMA
from support import ROOT

# Fields the README documents ahead of the schema on this branch: the lead adds detector.stick_band on main.
# Tolerated only while the schema lacks them; once the schema has them this set has no effect.
AHEAD_OF_SCHEMA: set = set()   # fields documented before the schema has them (none now)


def _strip_parens(text: str) -> str:
    out, depth = [], 0
    for ch in text:
        if ch == "(":
            depth += 1
        elif ch == ")":
            depth = max(depth - 1, 0)
        elif depth == 0:
            out.append(ch)
    return "".join(out)


def readme_fields(text: str) -> set[tuple[str, str]]:
    """(table, field) named in the first column of scenarios/README.md's table ("" = top level): a `[table]`
    or `[[table]]` opens a table for that row and the rows after it; values in parentheses are not fields."""
    fields, table = set(), ""
    for line in text.splitlines():
        if not line.startswith("| `"):
            continue
        cell = _strip_parens(line.split(" | ")[0].lstrip("| "))
        for tok in re.findall(r"`([^`]+)`", cell):
            m = re.fullmatch(r"\[\[?([a-z_.]+)\]\]?\s*([a-z_0-9]*)", tok)
            if m:
                table = m.group(1)
                tok = m.group(2)
            if re.fullmatch(r"[a-z_][a-z_0-9]*", tok or ""):
                fields.add((table, tok))
    return fields


def schema_fields() -> set[tuple[str, str]]:
    out = set()
    for table, fields in SCHEMA.items():
        for name, typ in fields.items():
            if typ in (dict, list) and (f"{table}.{name}".strip(".") in SCHEMA):
                continue                                   # a sub-table ([plant.sensors], [[event]], ...)
            out.add((table, name))
    return out


def test_scenario_table_matches_the_schema():
    doc = readme_fields((ROOT / "scenarios" / "README.md").read_text())
    schema = schema_fields()
    missing = sorted(schema - doc)
    unknown = sorted(doc - schema - AHEAD_OF_SCHEMA)
    assert not missing, f"scenarios/README.md lacks the schema fields {missing}"
    assert not unknown, f"scenarios/README.md names fields the schema lacks: {unknown}"


def test_readme_parser_sees_what_it_should():
    """The check above is only as good as the parser: a table row's fields, not its values, are read."""
    text = ("| `name`, `seed` | x |\n| `[detector] kind` (`residual`, `momentum`) | y |\n"
            "| `k` (per joint, `4`), `persistence_ms` | z |\n| `[[event]] shape` (`pulse`) | w |\n")
    assert readme_fields(text) == {("", "name"), ("", "seed"), ("detector", "kind"), ("detector", "k"),
                                   ("detector", "persistence_ms"), ("event", "shape")}


def test_ranges_name_only_schema_fields():
    schema = {(t, f) for t, fs in SCHEMA.items() for f in fs}
    for key in list(RANGES) + list(INTS) + list(VEC3):
        assert key in schema, key


def _fake_run():
    n, steps = 2, 5
    log = {"r": np.zeros((steps, n)), "contact_force": np.zeros((steps, 1))}
    return SimpleNamespace(log=log, a_hat=np.ones(3), a_true=np.ones(3) * 1.1, scenario="s", robot="planar2",
                           controller="adaptive", detector="residual", t=np.arange(1, steps + 1) * 1e-3,
                           detected=False, t_detect=None, t_contact=None, delay_ms=None, obstacles={}, wall_s=0.1,
                           step_us={"total": 1.0}, fault=None)


def _summary_table(path) -> set:
    """The field names of the `## summary.json...` section's table in a markdown file."""
    text = path.read_text()
    sec = text[re.search(r"^#+ summary\.json", text, flags=re.M).start():]
    sec = sec[:sec.index("\n## ", 1)] if "\n## " in sec[1:] else sec
    return {tok for line in sec.splitlines() if line.startswith("| `")
            for tok in re.findall(r"`([a-zA-Z_0-9]+)`", line.split(" | ")[0])}


def test_readme_documents_every_summary_field():
    """summary.json's fields are docs/run.md's table, no more and no less."""
    from armguard.runtime.run_commands import run_summary

    s = run_summary(_fake_run(), SimpleNamespace(base_param_names=["a", "b", "c"]))
    documented = _summary_table(ROOT / "docs" / "run.md")
    assert set(s) <= documented, f"docs/run.md's summary.json table lacks {sorted(set(s) - documented)}"
    optional = {"levels"}                       # written only with a thresholds file (the two levels)
    assert documented - optional <= set(s), f"docs/run.md's summary.json table names fields run_summary lacks: " \
                                 f"{sorted(documented - set(s))}"


def test_summary_alarm_fields_schema():
    """The alarm fields' types: a false alarm with its joints and reaction, and a quiet run."""
    from armguard.runtime.run_commands import run_summary

    names = SimpleNamespace(base_param_names=["a", "b", "c"])
    fake = _fake_run()
    fake.detected, fake.t_detect, fake.t_contact, fake.false_alarm = True, 0.2, 0.8, True
    fake.alarm_joints, fake.reaction = [2], {"kind": "stop", "delay_ms": 0.0, "t_s": 0.2}
    s = run_summary(fake, names)
    assert s["false_alarm"] is True and s["alarm_joints"] == [2] and s["delay_ms"] is None
    assert set(s["reaction"]) == {"kind", "delay_ms", "t_s"}
    q = run_summary(_fake_run(), names)
    assert q["false_alarm"] is False and q["alarm_joints"] is None


def test_no_committed_file_is_ignored():
    try:
        out = subprocess.run(["git", "ls-files", "-ci", "--exclude-standard"], cwd=ROOT, capture_output=True,
                             text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("not a git checkout")
    assert out.strip() == "", f"committed and also in .gitignore: {out.split()}"
