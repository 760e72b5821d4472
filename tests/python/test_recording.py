# test_recording.py: hapto.read_recording against recordings the hapto program writes
# (`hapto run --record`): the header, every tick's command against the same run in
# hapto.Engine (virtual time repeats bit for bit), the samples against the device model,
# the physics steps, a joint and a Cartesian device, and a bad file raised as the CLI says it.
import numpy as np
import pytest

import hapto
from conftest import SOURCE_DIR, cli_json, run_cli

DEFAULT = str(SOURCE_DIR / "scenes" / "default.yaml")
WALL = str(SOURCE_DIR / "scenes" / "wall.yaml")


def record(tmp_path, scene, device, seconds):
    rec = tmp_path / "run.rec"
    summary = cli_json("run", scene, "--device", device, "--duration", seconds, "--no-frames",
                       "--out", tmp_path / "run", "--record", rec)
    return str(rec), summary


def test_a_joint_device_field_by_field(tmp_path):
    path, summary = record(tmp_path, DEFAULT, "sim", 1.0)
    r = hapto.read_recording(path)
    assert r["scene"] == DEFAULT and r["device"] == "sim" and not r["truncated"]
    assert r["haptic_rate_hz"] == summary["haptic_rate_hz"]
    ticks, steps = r["ticks"], r["steps"]
    assert isinstance(ticks, np.ndarray) and ticks.flags.owndata and ticks.dtype.names
    n = summary["ticks"]
    assert len(ticks) == n
    assert np.array_equal(ticks["tick"], np.arange(1, n + 1))  # each tick once, in order
    assert not ticks["cartesian"].any()
    # the commands sent are the joint torques of the same run in hapto.Engine, bit for bit
    e = hapto.Engine(DEFAULT, device="sim")
    e.run(1.0)
    tr = e.trace()
    assert np.array_equal(ticks["sent"]["tau"], tr["tau"])
    assert np.abs(ticks["sent"]["tau"]).max() > 0  # the hand presses the organ
    # the samples: the device clock advances, one new sample a tick, and the joint angles
    # read are a pose the model's forward kinematics solves
    s = ticks["sample"]
    assert (np.diff(s["t"]) > 0).all() and (np.diff(s["sequence"].astype(np.int64)) == 1).all()
    assert (s["status"] == 0).all()
    p, status = hapto.device.load_model().fk(s["alpha"])
    assert (status == hapto.device.OK).all()
    # the tool moved: the positions FK gives span what the trace's tool spans
    assert np.isclose(np.ptp(p, axis=0).max(), np.ptp(tr["tool"], axis=0).max(), rtol=0.05)
    # physics steps: as many as the run made, each applying a tick already run
    assert len(steps) == summary["physics_steps"] > 0
    assert np.array_equal(steps["step"], np.arange(1, len(steps) + 1))
    assert (steps["impulses_tick"] <= n).all() and (np.diff(steps["impulses_tick"]) >= 0).all()
    assert (ticks["poses_step"] <= len(steps)).all()


def test_a_cartesian_device(tmp_path):
    path, summary = record(tmp_path, WALL, "ideal", 0.5)
    r = hapto.read_recording(path)
    t = r["ticks"]
    assert r["device"] == "ideal" and len(t) == summary["ticks"] and t["cartesian"].all()
    e = hapto.Engine(WALL, device="ideal")
    e.run(0.5)
    tr = e.trace()
    # the force sent in the device's frame has the trace's magnitude, tick for tick
    assert np.allclose(np.linalg.norm(t["tool_sent"]["f_D"], axis=1),
                       np.linalg.norm(tr["force"], axis=1), rtol=1e-9, atol=1e-12)
    assert np.allclose(t["tool"]["R_DT"] @ np.swapaxes(t["tool"]["R_DT"], 1, 2), np.eye(3))


def test_a_bad_file_is_raised_as_hapto_replay_says_it(tmp_path):
    path, _ = record(tmp_path, WALL, "sim", 0.1)
    data = open(path, "rb").read()
    for name, content in [("garbage.rec", b"not a recording at all\n"),
                          ("header.rec", data[:10])]:
        bad = tmp_path / name
        bad.write_bytes(content)
        cli = run_cli("replay", bad, expect=None)
        assert cli.returncode != 0
        with pytest.raises(hapto.InputError) as e:
            hapto.read_recording(bad)
        assert cli.stderr.strip() == "hapto: " + str(e.value)
        assert e.value.file == str(bad)
    # a cut last record is dropped and reported, as replay reports it
    cut = tmp_path / "cut.rec"
    cut.write_bytes(data[:-5])
    r = hapto.read_recording(cut)
    assert r["truncated"] and len(r["ticks"]) < len(hapto.read_recording(path)["ticks"])
    with pytest.raises(hapto.InputError):
        hapto.read_recording(tmp_path / "missing.rec")
    with pytest.raises(TypeError, match="path"):
        hapto.read_recording(3)


def test_two_devices_one_file_per_hand(tmp_path):
    # scenes/bimanual.yaml: hapto run --record FILE writes FILE and FILE's name with .hand1
    # before the extension; each reads on its own, hand 0 and 1 of 2, of one run, each with
    # its own commands and every physics step
    scene = str(SOURCE_DIR / "scenes" / "bimanual.yaml")
    rec = tmp_path / "two.rec"
    summary = cli_json("run", scene, "--duration", 1.5, "--no-frames", "--out", tmp_path / "run",
                       "--record", rec)
    assert summary["recordings"] == [str(rec), str(tmp_path / "two.hand1.rec")]
    a, b = (hapto.read_recording(p) for p in summary["recordings"])
    assert (a["hand"], a["hands"], b["hand"], b["hands"]) == (0, 2, 1, 2)
    assert a["run_id"] == b["run_id"]
    assert len(a["ticks"]) == len(b["ticks"]) == summary["ticks"]
    assert np.array_equal(a["steps"]["step"], b["steps"]["step"])
    assert not np.array_equal(a["ticks"]["sent"]["tau"], b["ticks"]["sent"]["tau"])
