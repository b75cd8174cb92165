"""`armguard bench report`: the results page is built from the results folder alone."""

import json

import pytest

from armguard.errors import InputError
from armguard.runtime.bench import pages


def _write(folder, name, obj):
    (folder / name).write_text(json.dumps(obj))


def test_page_prints_the_files_rows_and_lists_what_is_missing(tmp_path):
    machine = {"cpu": "TestCPU 9000", "cpus": 2, "python": "3.11", "date": "2026-01-01 00:00:00"}
    _write(tmp_path, "kernels.json", {"machine": machine, "ratios": [], "rows": [
        {"robot": "arm3", "function": "regressor_sl", "mode": "c", "median_us": 0.125},
        {"robot": "arm3", "function": "regressor_sl", "mode": "python_checked", "median_us": 0.5},
        {"robot": "arm3", "function": "regressor_sl", "mode": "pinocchio", "median_us": 5.0}]})
    (tmp_path / "detection").mkdir()
    (tmp_path / "detection" / "report.md").write_text(
        "# t\n\nsummary line 42 records\n\n## Headline: arm3\n\n| a | b |\n|---|---|\n| x | 7 |\n\n"
        "## Other\n\nnot copied\n")
    text = pages.build_page(tmp_path)
    assert "TestCPU 9000" in text and "0.125" in text
    assert "| arm3 | regressor_sl | 0.125 | – | 0.5 | 5 | 10 |" in text      # Pinocchio / checked = 10, computed
    assert "### Headline: arm3" in text and "| x | 7 |" in text and "not copied" not in text
    assert "summary line 42 records" in text
    assert "`loop.json`" in text.split("## Not in this results folder")[1]


def test_report_refuses_a_missing_folder_and_writes_atomically(tmp_path):
    with pytest.raises(InputError, match="no benchmark results"):
        pages.write_page(tmp_path / "absent", tmp_path / "page.md")
    assert not (tmp_path / "page.md").exists()
    (tmp_path / "res").mkdir()
    out = pages.write_page(tmp_path / "res", tmp_path / "page.md")
    assert out.read_text().startswith("# armguard results")
