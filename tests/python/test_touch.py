# test_touch.py: hapto.touch against `hapto touch --json`: the same keys in the same order
# and the same figures (timings apart) on a mesh from assets/ and on an icosphere, the
# figures' own properties (a finer sphere feels closer to K (D - sag)), a missing file as
# the CLI says it, bad arguments named, and Ctrl-C (KeyboardInterrupt within 0.2 s).
import json

import pytest

import hapto
from conftest import SOURCE_DIR, assert_ctrl_c_stops, close, run_cli

TIMINGS = ("tick_us_p50", "tick_us_p99", "tick_us_max", "bvh_build_ms")
CUBE = str(SOURCE_DIR / "assets" / "meshes" / "textured_cube.obj")  # a unit cube at the origin
FANDISK = str(SOURCE_DIR / "assets" / "meshes" / "fandisk.obj")  # away from the origin


def cli_touch(mesh, *flags):
    r = run_cli("touch", "--mesh", mesh, *flags, "--json", expect=None)
    assert r.returncode in (0, 1), r.stderr  # 1: contact was lost on the way
    return json.loads(r.stdout), r.returncode


@pytest.mark.parametrize("mesh,radius,extra", [
    (CUBE, 0.5, {"stiffness": 5000.0, "ticks": 1500}),
    (FANDISK, 0.5, {"depth": 0.01, "stiffness": 500.0, "ticks": 300}),  # never touched
    ("icosphere:4", 0.05, {"ticks": 2000, "proxy_radius": 0.001}),
])
def test_touch_is_the_clis(mesh, radius, extra):
    flags = ["--sphere-radius", radius]
    for k, v in extra.items():
        flags += ["--" + k.replace("_", "-"), v]
    cli, status = cli_touch(mesh, *flags)
    py = hapto.touch(mesh, sphere_radius=radius, **extra)
    assert list(py) == list(cli)
    for k in cli:
        if k in TIMINGS:
            assert py[k] >= 0.0
        elif isinstance(cli[k], float):
            assert close(py[k], cli[k]), (k, py[k], cli[k])
        else:
            assert py[k] == cli[k], k
    assert (py["contact_lost_ticks"] == 0) == (status == 0)
    assert py["triangles"] > 0
    assert (py["force_mean_n"] > 0.0) == (py["contact_lost_ticks"] < py_ticks(extra))


def py_ticks(extra):
    return extra.get("ticks", 10000)


def test_a_finer_sphere_feels_closer_to_the_sphere():
    coarse = hapto.touch("icosphere:2", sphere_radius=0.05, ticks=1000)
    fine = hapto.touch("icosphere:5", sphere_radius=0.05, ticks=1000)
    assert fine["triangles"] > coarse["triangles"]
    assert fine["force_rel_error_max"] < coarse["force_rel_error_max"]
    # K D on the true sphere: 1000 N/m times 2 mm
    assert abs(fine["force_mean_n"] - 2.0) < abs(coarse["force_mean_n"] - 2.0) + 1e-12


def test_bad_input():
    missing = "/nonexistent/mesh.obj"
    cli = run_cli("touch", "--mesh", missing, "--sphere-radius", 0.05, expect=3)
    with pytest.raises(hapto.InputError) as e:
        hapto.touch(missing, sphere_radius=0.05)
    assert cli.stderr.strip() == "hapto: " + str(e.value)
    with pytest.raises(ValueError, match="depth"):
        hapto.touch("icosphere:3", sphere_radius=0.05, depth=0.06)
    with pytest.raises(ValueError, match="proxy_radius"):
        hapto.touch("icosphere:3", sphere_radius=0.05, proxy_radius=-0.001)
    with pytest.raises(ValueError, match="icosphere"):
        hapto.touch("icosphere:x", sphere_radius=0.05)
    with pytest.raises(TypeError, match="sphere_radius"):
        hapto.touch("icosphere:3", sphere_radius="0.05")
    with pytest.raises(TypeError, match="mesh"):
        hapto.touch(3, sphere_radius=0.05)
    with pytest.raises(TypeError):
        hapto.touch("icosphere:3")  # sphere_radius is required


def test_ctrl_c_stops_it_within_0_2_s():
    assert_ctrl_c_stops(
        lambda: hapto.touch("icosphere:3", sphere_radius=0.05, ticks=2_000_000))
