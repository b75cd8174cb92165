"""The README's commands: every `armguard` line parses, and the quickstart runs end to end (exit 0 each)."""

import re
import shlex
import subprocess
import sys

import pytest

from support import ROOT

README = (ROOT / "README.md").read_text()


def sh_blocks(text: str, section: str | None = None) -> list[str]:
    """The lines of the ```sh blocks (of one `## section` when given), comments stripped, blank lines dropped."""
    if section is not None:
        start = text.index(f"\n## {section}\n")
        end = text.find("\n## ", start + 1)
        text = text[start:end if end > 0 else None]
    lines = []
    for block in re.findall(r"```sh\n(.*?)```", text, flags=re.S):
        for ln in block.splitlines():
            ln = ln.split(" #")[0].strip()
            if ln and not ln.startswith("#"):
                lines.append(ln)
    return lines


def test_the_readme_opens_with_the_demo_and_the_tests():
    first = sh_blocks(README)[:2]
    assert first == ["make demo", "make test"]
    make_targets = set(re.findall(r"^([a-z-]+):", (ROOT / "Makefile").read_text(), flags=re.M))
    assert {"demo", "test", "help"} <= make_targets
    assert (ROOT / "Makefile").read_text().split("\n.PHONY")[1].split("\n\n", 1)[1].startswith("help:")


def test_every_armguard_command_in_the_readme_parses():
    from armguard.cli import build_parser

    ap = build_parser()
    cmds = [c for c in sh_blocks(README) if c.startswith("armguard ")]
    assert len(cmds) >= 5
    for c in cmds:
        try:
            ap.parse_args(shlex.split(c)[1:])
        except SystemExit as e:                                  # argparse's way of refusing
            raise AssertionError(f"README command does not parse: {c}") from e


def test_every_make_target_in_the_readme_exists():
    targets = set(re.findall(r"^([a-z-]+):", (ROOT / "Makefile").read_text(), flags=re.M))
    for c in sh_blocks(README):
        if c.startswith("make "):
            assert c.split()[1] in targets, c


@pytest.mark.slow
def test_the_quickstart_runs(tmp_path):
    for c in sh_blocks(README, "Quickstart") + sh_blocks(README, "Your own arm"):
        argv = shlex.split(c)
        assert argv[0] == "armguard", c
        p = subprocess.run([sys.executable, "-m", "armguard.cli", *argv[1:]], cwd=tmp_path,
                           capture_output=True, text=True, timeout=900)
        assert p.returncode == 0, f"{c}\n{p.stdout[-2000:]}\n{p.stderr[-2000:]}"
