"""Bad specs are refused with the file, the field and the problem named, exit status 2."""

import subprocess
import sys

import pytest

from armguard.cli import main
from armguard.derive.spec import SpecError, load_spec
from support import ROOT

GOOD = (ROOT / "robots" / "planar2.toml").read_text()

CASES = [
    # (description, old text, new text, field in the message, words in the message)
    ("missing field", "mass = 2.0 ", "", "link[1].mass", "missing"),
    ("unknown field", "Fc = 0.3 ", "Fc = 0.3\nfriction_model = 'lugre'\n", "link[1].friction_model", "unknown"),
    ("unknown top field", 'name = "planar2"', 'name = "planar2"\ncolour = "red"', "colour", "unknown"),
    ("non-finite", "a = 1.0 ", "a = nan ", "link[1].a", "finite"),
    ("infinite in vector", "com = [-0.5, 0.0, 0.0]", "com = [-0.5, inf, 0.0]", "link[1].com[1]", "finite"),
    ("non-positive mass", "mass = 2.0 ", "mass = -2.0 ", "link[1].mass", "positive"),
    ("zero mass", "mass = 1.5\n", "mass = 0.0\n", "link[2].mass", "positive"),
    ("not positive definite", "inertia = [0.004, 0.1667, 0.1667, 0.0, 0.0, 0.0]",
     "inertia = [0.004, 0.1667, -0.1667, 0.0, 0.0, 0.0]", "link[1].inertia", "positive definite"),
    ("not symmetric PD (products)", "inertia = [0.004, 0.1667, 0.1667, 0.0, 0.0, 0.0]",
     "inertia = [0.004, 0.1667, 0.1667, 0.0, 0.5, 0.0]", "link[1].inertia", "positive definite"),
    ("triangle inequality", "inertia = [0.003, 0.08, 0.08, 0.0, 0.0, 0.0]",
     "inertia = [0.01, 0.01, 0.08, 0.0, 0.0, 0.0]", "link[2].inertia", "triangle"),
    ("unknown convention", 'convention = "standard"', 'convention = "sideways"', "convention", "unknown convention"),
    ("wrong type", 'name = "planar2"', "name = 3", "name", "must be a str"),
    ("bad limits", "q_max = 3.14159    # rad", "q_max = -4.0", "link[1].q_max", "exceed"),
    ("missing source", 'friction = "chosen here: test values, not published"\n', "", "sources.friction", "missing"),
    ("bad joint type", 'joint = "revolute"', 'joint = "helical"', "link[1].joint", "unsupported"),
    ("bad TOML", "[sources]", "[sources", "<file>", "TOML"),
]


@pytest.mark.parametrize("desc,old,new,field,words", CASES, ids=[c[0] for c in CASES])
def test_bad_spec_names_file_and_field(tmp_path, desc, old, new, field, words):
    assert old in GOOD, f"test case {desc!r} no longer matches planar2.toml"
    path = tmp_path / "bad.toml"
    path.write_text(GOOD.replace(old, new, 1))
    with pytest.raises(SpecError) as err:
        load_spec(path)
    assert err.value.field == field
    assert str(path) in str(err.value) and words in str(err.value)


def test_cli_exit_status_2_and_nothing_written(tmp_path, capsys):
    path = tmp_path / "bad.toml"
    path.write_text(GOOD.replace("mass = 2.0 ", "mass = -1.0 "))
    out = tmp_path / "gen"
    assert main(["derive", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert str(path) in err and "link[1].mass" in err
    assert not out.exists()


def test_cli_subprocess_exit_status(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(GOOD.replace('convention = "standard"', 'convention = "dh"'))
    proc = subprocess.run([sys.executable, "-m", "armguard.cli", "derive", str(path)],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert "convention" in proc.stderr and str(path) in proc.stderr


def test_shipped_specs_load_and_cite_sources(robot):
    spec = load_spec(robot)
    assert spec.n == len(spec.links) >= 2
    assert all(spec.sources[k].strip() for k in ("dh", "inertial", "friction", "limits"))
    assert spec.params().shape == (12 * spec.n,)


# --- physical checks, joint-limit hint --------------------------------------------------------------------------

PLANAR2_L1_INERTIA = "inertia = [0.004, 0.1667, 0.1667, 0.0, 0.0, 0.0]"


@pytest.mark.parametrize("inertia,words", [
    ("[1e-300, 1e-300, 1e-300, 0.0, 0.0, 0.0]", "below the floor"),     # a placeholder, not a link
    ("[1e-7, 1e-7, 1e-7, 0.0, 0.0, 0.0]", "below the floor"),           # 2 kg with r_gyr 0.2 mm
    ("[0.01, 0.01, 0.0201, 0.0, 0.0, 0.0]", "triangle"),               # a + b < c by 0.5 %
])
def test_unphysical_inertia_refused(tmp_path, inertia, words):
    assert PLANAR2_L1_INERTIA in GOOD
    path = tmp_path / "bad.toml"
    path.write_text(GOOD.replace(PLANAR2_L1_INERTIA, f"inertia = {inertia}", 1))
    with pytest.raises(SpecError) as err:
        load_spec(path)
    assert err.value.field == "link[1].inertia" and words in str(err.value) and str(path) in str(err.value)


def test_thin_plate_on_the_triangle_edge_accepted(tmp_path):
    """a + b = c (a flat plate) written with rounding passes: the tolerance is relative, 1e-6."""
    path = tmp_path / "plate.toml"
    path.write_text(GOOD.replace(PLANAR2_L1_INERTIA, "inertia = [0.01, 0.02, 0.030000001, 0.0, 0.0, 0.0]", 1))
    load_spec(path)


@pytest.mark.parametrize("value", [6.2832, 6.28318530718, -6.2832])
def test_two_pi_joint_limits_accepted(tmp_path, value):
    key = "q_max = 3.14159" if value > 0 else "q_min = -3.14159"
    assert key in GOOD
    path = tmp_path / "lim.toml"
    path.write_text(GOOD.replace(key, f"{key.split('=')[0]}= {value}", 1))
    assert value in (load_spec(path).links[0].q_max, load_spec(path).links[0].q_min)


@pytest.mark.parametrize("value,hint", [(7.0, False), (170.0, True)])
def test_degrees_hint_only_far_beyond_two_pi(tmp_path, value, hint):
    path = tmp_path / "lim.toml"
    path.write_text(GOOD.replace("q_max = 3.14159", f"q_max = {value}", 1))
    with pytest.raises(SpecError) as err:
        load_spec(path)
    assert err.value.field == "link[1].q_max" and "2 pi" in str(err.value)
    assert ("degrees by mistake" in str(err.value)) == hint


def test_shipped_robots_and_plants_pass_the_physical_checks():
    for path in sorted((ROOT / "robots").glob("*.toml")) + sorted((ROOT / "robots" / "plants").glob("*.toml")):
        load_spec(path)
