"""The paper cup's inputs through the CLI: what a cup's position is, a plant spec of its own with the default
cup, and `calibrate --out` over an existing file.

- A cup's `position` is [x, y] m (its axis), with `stand_top` m: a cup given the default placement's values
  explicitly is the same cup as the default one (same run, same peak force).
- The default cup placement is computed from arm3's kinematics, so a plant spec of arm3 under another name
  (same kinematics, other inertials) runs with it.
- `calibrate --out` replaces only a previous thresholds file.
"""

from __future__ import annotations

import json
import tomllib

import pytest
from valid_inputs import toml_dumps

from armguard.cli import main
from support import ROOT


def _short_cup(tmp_path, name="cupshort", **obstacle) -> str:
    """scenarios/cup.toml cut to just after the touch (1.84 s), from the nominal estimate, no detector."""
    d = tomllib.loads((ROOT / "scenarios" / "cup.toml").read_text())
    d.update(name=name, duration=2.0)
    d["controller"] = {"kind": "adaptive", "initial": "nominal"}
    d["detector"] = {"kind": "none"}
    d["obstacle"] = [{"kind": "cup", "collapse": False, **obstacle}]
    path = tmp_path / f"{name}.toml"
    path.write_text(toml_dumps(d))
    return str(path)


def _cup(out) -> dict:
    return json.loads((out / "summary.json").read_text())["obstacles"]["cup1"]


def test_cup_position_is_x_y_with_stand_top(tmp_path):
    from armguard.derive.spec import load_spec
    from armguard.sim.cup_placement import default_cup_placement

    pl = default_cup_placement(load_spec("arm3"))
    assert main(["run", "--scenario", _short_cup(tmp_path), "--out", str(tmp_path / "a")]) == 0
    explicit = _short_cup(tmp_path, "cupxy", position=list(pl.position), stand_top=pl.stand_top)
    assert main(["run", "--scenario", explicit, "--out", str(tmp_path / "b")]) == 0
    a, b = _cup(tmp_path / "a"), _cup(tmp_path / "b")
    assert a["peak_force"] > 5.0                                    # it was touched and pressed
    assert b["peak_force"] == pytest.approx(a["peak_force"], rel=1e-9)
    # 5 mm lower: the arm meets it later
    lower = _short_cup(tmp_path, "cuplow", position=list(pl.position), stand_top=pl.stand_top - 0.005)
    assert main(["run", "--scenario", lower, "--out", str(tmp_path / "c")]) == 0
    t = {k: json.loads((tmp_path / k / "summary.json").read_text())["t_contact_s"] for k in "abc"}
    assert t["a"] == t["b"] and t["c"] > t["a"] + 0.01, t


def test_cup_position_with_3_entries_is_refused(tmp_path, capsys):
    bad = _short_cup(tmp_path, "cup3", position=[0.475, 0.0, 0.6], stand_top=0.6)
    assert main(["run", "--scenario", bad, "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert bad in err and "obstacle[1].position" in err and "[x, y]" in err
    assert not (tmp_path / "x").exists()


def _renamed_plant(tmp_path) -> str:
    """arm3 under another name, 20 % heavier forearm: a plant spec of its own with arm3's kinematics."""
    text = (ROOT / "robots" / "arm3.toml").read_text().replace('name = "arm3"', 'name = "arm3_plant_seed7"', 1)
    assert "arm3_plant_seed7" in text
    d = tomllib.loads(text)
    d["link"][2]["mass"] *= 1.2
    path = tmp_path / "arm3_plant_seed7.toml"
    path.write_text(toml_dumps(d))
    return str(path)


def test_default_cup_with_a_renamed_plant_spec(tmp_path):
    plant = _renamed_plant(tmp_path)
    sc = _short_cup(tmp_path)
    assert main(["run", "--scenario", sc, "--plant", plant, "--out", str(tmp_path / "p")]) == 0
    assert main(["run", "--scenario", sc, "--out", str(tmp_path / "d")]) == 0
    heavy, default = _cup(tmp_path / "p"), _cup(tmp_path / "d")
    assert heavy["peak_force"] > 5.0 and heavy["peak_force"] != default["peak_force"]   # another plant, same cup
    # the same through the scenario's [plant] spec
    d = tomllib.loads((tmp_path / "cupshort.toml").read_text())
    d["plant"] = {"spec": plant}
    (tmp_path / "cupspec.toml").write_text(toml_dumps({**d, "name": "cupspec"}))
    assert main(["run", "--scenario", str(tmp_path / "cupspec.toml"), "--out", str(tmp_path / "s")]) == 0
    assert _cup(tmp_path / "s")["peak_force"] == pytest.approx(heavy["peak_force"], rel=1e-9)


def test_default_cup_placement_follows_kinematics_not_name(tmp_path):
    from armguard.derive.spec import load_spec
    from armguard.sim.cup_placement import default_cup_placement

    base = default_cup_placement(load_spec("arm3"))
    assert default_cup_placement(load_spec(_renamed_plant(tmp_path))) == base
    d = tomllib.loads((ROOT / "robots" / "arm3.toml").read_text())
    d["name"] = "arm3"
    d["link"][2]["a"] = 0.40                       # another forearm: the default placement does not fit it
    other = tmp_path / "arm3_short.toml"
    other.write_text(toml_dumps(d))
    with pytest.raises(ValueError, match="kinematics"):
        default_cup_placement(load_spec(str(other)))


def test_calibrate_refuses_to_replace_a_file_it_did_not_write(tmp_path, capsys):
    mine = tmp_path / "notes.txt"
    mine.write_text("my notes\n")
    assert main(["calibrate", "planar2", "--identify", "1", "--out", str(mine)]) == 2
    err = capsys.readouterr().err
    assert str(mine) in err and "--out" in err and "thresholds file" in err
    assert mine.read_text() == "my notes\n"
    js = tmp_path / "other.json"
    js.write_text('{"robot": "arm3"}')                      # JSON, but not a thresholds file
    assert main(["calibrate", "planar2", "--identify", "1", "--out", str(js)]) == 2
    assert js.read_text() == '{"robot": "arm3"}'


def test_calibrate_replaces_a_previous_thresholds_file(tmp_path):
    from valid_inputs import calibration_data

    from armguard.validate import check_out_file, is_thresholds_file

    prev = tmp_path / "thr.json"
    prev.write_text(json.dumps(calibration_data()))
    assert is_thresholds_file(prev)
    assert check_out_file(prev, "--out", replaces=is_thresholds_file) == prev
    assert check_out_file(tmp_path / "new.json", "--out", replaces=is_thresholds_file)    # a new file is fine
    for junk in (b"\xff\xfe", b"[1, 2]", b'{"mu": [1], "sigma": [1]}', b"{" * 100000):
        prev.write_bytes(junk)
        assert not is_thresholds_file(prev)


@pytest.mark.slow   # 20 s identification of planar2 + calibration
def test_calibrate_cli_writes_over_its_own_file(tmp_path):
    out = tmp_path / "thr.json"
    assert main(["calibrate", "planar2", "--identify", "20", "--calibrate-s", "4", "--repeats", "2",
                 "--out", str(out)]) == 0
    first = out.read_text()
    assert main(["calibrate", "planar2", "--identify", "20", "--calibrate-s", "4", "--repeats", "2",
                 "--out", str(out)]) == 0
    assert json.loads(out.read_text())["robot"] == "planar2" and first
    assert {p.name for p in tmp_path.iterdir()} == {"thr.json"}                        # no temp file left


@pytest.mark.parametrize("argv,flag", [
    (["demo", "--identify", "-1"], "--identify"), (["demo", "--identify", "nan"], "--identify"),
    (["demo", "--seeds", "0"], "--seeds"), (["demo", "--jobs", "0"], "--jobs"),
    (["calibrate", "planar2", "--out", "x.json", "--identify", "0"], "--identify"),
    (["calibrate", "planar2", "--out", "x.json", "--repeats", "0"], "--repeats"),
    (["calibrate", "planar2", "--out", "x.json", "--calibrate-s", "0.001"], "--calibrate-s"),
])
def test_bad_numbers_on_the_command_line(tmp_path, monkeypatch, capsys, argv, flag):
    """Used to end in internal errors (an empty identification, NaN steps, a calibration of no samples)."""
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as e:
        main(argv)
    assert e.value.code == 2
    assert f"argument {flag}:" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_calibration_too_short_for_the_tail_fit_is_refused_up_front(tmp_path, monkeypatch, capsys):
    """One 2 s run cannot give the 4 blocks of 1 s the tail fit needs: exit 2 naming --calibrate-s, before the
    identification runs (it used to be an internal error after it)."""
    monkeypatch.chdir(tmp_path)
    assert main(["calibrate", "planar2", "--out", "x.json", "--calibrate-s", "2", "--repeats", "1"]) == 2
    err = capsys.readouterr().err
    assert "'--calibrate-s'" in err and "4 blocks" in err
    assert list(tmp_path.iterdir()) == []

