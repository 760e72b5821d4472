# test_engine.py: hapto.Engine in virtual time against `hapto run --json` (the same keys, and
# the same ticks, forces and energy: virtual time repeats bit for bit), its trace and state,
# step() against run(), the ideal device, bad arguments, and Ctrl-C: a thread sends SIGINT
# once the run is under way and KeyboardInterrupt arrives within 0.2 s.

import numpy as np
import pytest

import hapto
from conftest import SOURCE_DIR, assert_ctrl_c_stops, cli_json, close

DEFAULT = str(SOURCE_DIR / "scenes" / "default.yaml")
WALL = str(SOURCE_DIR / "scenes" / "wall.yaml")
COMPARED = ["scene", "device", "mode", "duration_s", "haptic_rate_hz", "ticks",
            "missed_deadlines", "device_faults", "kinematic_faults", "joint_limit_faults",
            "non_finite", "runaway", "watchdog_events", "served_ticks", "device_failed",
            "warnings", "max_force_n", "energy_into_hand_j", "physics_steps", "dynamic_bodies",
            "stopped_by_signal"]


@pytest.mark.parametrize("scene,device", [(DEFAULT, "sim"), (WALL, "sim"), (DEFAULT, "ideal")])
def test_summary_is_the_clis(tmp_path, scene, device):
    cli = cli_json("run", scene, "--device", device, "--duration", 1.0, "--no-frames", "--out",
                   tmp_path / "run")
    e = hapto.Engine(scene, device=device)
    e.run(1.0)
    s = e.summary()
    assert list(s) == [k for k in cli if k not in ("recording", "recording_error",
                                                   "files_error", "frames_error")]
    for k in COMPARED:
        if isinstance(cli[k], float):
            assert close(s[k], cli[k]), (k, s[k], cli[k])
        else:
            assert s[k] == cli[k], k
    assert s["ticks"] == 1000
    if scene == DEFAULT:  # the hand is in the organ from 0.7 s on
        assert s["max_force_n"] > 0.1 and s["physics_steps"] > 0
    assert s["frames_rendered"] == 0 and s["out_dir"] is None and s["wall_time_s"] > 0


def test_trace_and_state():
    e = hapto.Engine(DEFAULT)
    e.run(0.25)
    tr = e.trace()
    n = e.ticks
    assert n == 250 and set(tr) == {"t", "tool", "tool_v", "proxy", "force", "tau", "contact"}
    assert tr["t"].shape == (n,) and tr["contact"].dtype == bool
    for k in ("tool", "tool_v", "proxy", "force", "tau"):
        assert tr[k].shape == (n, 3) and tr[k].dtype == np.float64
        assert tr[k].flags.owndata
    assert np.allclose(np.diff(tr["t"]), 1.0 / e.rate_hz)
    st = e.state()
    assert st["t"] == tr["t"][-1] and st["tick"] == n - 1 or st["tick"] == n
    assert np.array_equal(st["force"], tr["force"][-1])
    assert np.array_equal(st["tool"], tr["tool"][-1])
    # the largest force of the trace is the summary's
    assert close(np.linalg.norm(tr["force"], axis=1).max(), e.summary()["max_force_n"])
    # the trace is a copy: running on leaves it as it was
    before = tr["force"].copy()
    e.run(0.05)
    assert np.array_equal(tr["force"], before) and len(e.trace()["t"]) == n + 50


def test_step_is_run_tick_by_tick():
    a = hapto.Engine(DEFAULT)
    a.run(0.2)
    b = hapto.Engine(DEFAULT)
    for _ in range(4):
        b.step(37)
    b.step(52)
    b.step()
    b.step(0)
    assert b.ticks == 201 and a.ticks == 200
    ta, tb = a.trace(), b.trace()
    for k in ta:
        assert np.array_equal(ta[k], tb[k][:200]), k


def test_a_scene_object_serves_several_engines():
    s = hapto.scene.load(WALL)
    e1, e2 = hapto.Engine(s), hapto.Engine(s, device="sim")
    del s
    e1.run(0.1)
    e2.run(0.1)
    assert np.array_equal(e1.trace()["force"], e2.trace()["force"])


def test_bad_arguments():
    with pytest.raises(ValueError, match="device"):
        hapto.Engine(WALL, device="simulated")
    with pytest.raises(ValueError, match="virtual time"):
        hapto.Engine(WALL, device="serial:/dev/null")
    with pytest.raises(TypeError, match="device"):
        hapto.Engine(WALL, device=3)
    with pytest.raises(TypeError, match="scene"):
        hapto.Engine(3)
    with pytest.raises(ValueError, match="devices: hapto.Engine runs one device"):
        hapto.Engine(str(SOURCE_DIR / "scenes" / "bimanual.yaml"))
    e = hapto.Engine(WALL)
    with pytest.raises(ValueError, match="seconds"):
        e.run(-1.0)
    with pytest.raises(ValueError, match="seconds"):
        e.run(float("nan"))
    with pytest.raises(TypeError, match="seconds"):
        e.run("1")
    with pytest.raises(TypeError, match="ticks"):
        e.step(1.5)
    with pytest.raises(ValueError, match="ticks"):
        e.step(-1)
    assert e.ticks == 0


def test_ctrl_c_stops_a_run_within_0_2_s():
    e = hapto.Engine(DEFAULT)
    # under way once a tick has run (run() lets go of the GIL between chunks)
    assert_ctrl_c_stops(lambda: e.run(3600.0), under_way=lambda: e.ticks > 0)
    ran = e.ticks
    assert 0 < ran < 3600 * 1000
    assert e.summary()["stopped_by_signal"] and e.summary()["ticks"] == ran
    e.step(10)  # the engine goes on
    assert e.ticks == ran + 10
