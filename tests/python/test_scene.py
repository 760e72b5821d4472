# test_scene.py: hapto.scene.check against `hapto scene check --json`, hapto.scene.load, and
# hapto.InputError: its file, line, column and field where the broken file has its fault,
# and its message the CLI's.
import numpy as np
import pytest

import hapto
from conftest import SOURCE_DIR, cli_json, run_cli

BROKEN_LINE = "  - { point_m: [0.0, 0.0, 0.0], normal: [0, 0, 1], stiffness_n_per_m: -5 }"


@pytest.fixture
def broken(tmp_path):
    f = tmp_path / "broken.yaml"
    f.write_text("name: broken\nwalls:\n" + BROKEN_LINE + "\n")
    return str(f)


@pytest.mark.parametrize("name", ["default.yaml", "wall.yaml", "peg_in_hole.yaml"])
def test_check_is_the_clis(name):
    path = str(SOURCE_DIR / "scenes" / name)
    cli = cli_json("scene", "check", path)
    py = hapto.scene.check(path)
    assert list(py) == list(cli)  # the same keys in the same order
    assert py["valid"] and py["errors"] == [] and py["warnings"] == cli["warnings"]
    assert len(py["objects"]) == len(cli["objects"])
    for a, b in zip(py["objects"], cli["objects"]):
        assert set(a) == set(b) and a["cleaning"] == b["cleaning"]
        assert a["name"] == b["name"] and a["triangles"] == b["triangles"]
        assert a["bvh_build_ms"] >= 0.0  # a time measured, not compared


def test_a_broken_file_is_reported_as_the_cli_reports_it(broken):
    cli = cli_json("scene", "check", broken, expect=3)
    py = hapto.scene.check(broken)
    assert py == cli
    assert not py["valid"] and len(py["errors"]) == 1


def test_input_error_says_where(broken):
    with pytest.raises(hapto.InputError) as info:
        hapto.scene.load(broken)
    e = info.value
    assert isinstance(e, Exception) and not isinstance(e, (TypeError, ValueError))
    assert e.file == broken
    assert e.line == 3
    assert e.column == BROKEN_LINE.index("-5") + 1
    assert e.field == "walls[0].stiffness_n_per_m"
    assert str(e).startswith(f"{broken}:3:{e.column}: {e.field}: ")
    # the message `hapto run` prints (after its "hapto: ")
    assert run_cli("run", broken, expect=3).stderr.strip() == "hapto: " + str(e)
    with pytest.raises(hapto.InputError):
        hapto.Engine(broken)


def test_a_missing_file(tmp_path):
    missing = str(tmp_path / "none.yaml")
    with pytest.raises(hapto.InputError) as info:
        hapto.scene.load(missing)
    assert info.value.file == missing
    assert run_cli("run", missing, expect=3).stderr.strip() == "hapto: " + str(info.value)
    assert hapto.scene.check(missing)["errors"] == [str(info.value)]


def test_load_gives_the_scene():
    path = SOURCE_DIR / "scenes" / "default.yaml"
    s = hapto.scene.load(path)  # os.PathLike is a path too
    assert s.name == "default" and s.device == "sim" and s.path == str(path)
    assert s.duration_s == 4.0 and s.haptic_rate_hz == 1000.0
    assert [o["name"] for o in s.objects] == [o["name"] for o in hapto.scene.check(str(path))["objects"]]


def test_bad_arguments():
    for f in (hapto.scene.load, hapto.scene.check):
        with pytest.raises(TypeError, match="path"):
            f(3)
        with pytest.raises(TypeError, match="path"):
            f(np.zeros(3))
