# test_device.py: hapto.device against `hapto device report|fk|ik --json` and against
# properties of their own: FK(IK(p)) = p, the Jacobian against central differences, the
# gravity torque a gradient (its derivative symmetric), one pose the same as N poses, and
# TypeError / ValueError naming the argument for every wrong input.
import gc

import numpy as np
import pytest

import hapto
from conftest import SOURCE_DIR, cli_json, close, run_cli


@pytest.fixture(scope="module")
def model():
    return hapto.device.load_model()


@pytest.fixture(scope="module")
def report():
    return cli_json("device", "report")


def grid(model, n=7, shrink=1.0):
    """n^3 points over the workspace box."""
    w = model.workspace
    axes = [np.linspace(c - shrink * h, c + shrink * h, n)
            for c, h in zip(w["centre_m"], w["half_extent_m"])]
    return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)


def test_embedded_model_is_the_cli_default(model, report):
    assert model.name == report["model"]
    assert set(model.geometry) == set(report["geometry"])
    for k, v in report["geometry"].items():
        assert close(model.geometry[k], v), k
    for k in ("centre_m", "half_extent_m"):
        assert np.allclose(model.workspace[k], report["workspace"][k], rtol=1e-9, atol=0)
    assert close(model.joint_torque_nominal_nm, report["joint_torque_nominal_nm"])


def test_load_model_from_a_file_is_the_embedded_one(model):
    m = hapto.device.load_model(str(SOURCE_DIR / "device/models/delta7.yaml"))
    assert m.source.endswith("delta7.yaml")
    assert m.geometry == model.geometry
    a = np.array([[0.1, 0.2, 0.3], [0.4, 0.3, 0.2]])
    assert np.array_equal(m.fk(a)[0], model.fk(a)[0])


@pytest.mark.parametrize("alpha", [(0.1, 0.2, 0.3), (0.5, 0.4, 0.6), (-0.2, 0.3, 0.1)])
def test_fk_and_jacobian_are_the_cli_results(model, alpha):
    cli = cli_json("device", "fk", "--alpha", ",".join(map(str, alpha)), expect=None)
    p, status = model.fk(list(alpha))
    assert hapto.device.STATUS[int(status)] == cli["status"]
    if cli["status"] == "ok":
        assert np.allclose(p, cli["position_m"], rtol=1e-9, atol=1e-12)
        assert np.allclose(model.jacobian(alpha), cli["jacobian"], rtol=1e-9, atol=1e-12)
    else:
        assert np.isnan(p).all()


def test_ik_is_the_cli_result(model):
    c = model.workspace["centre_m"]
    for q in (c, c + [0.01, -0.02, 0.015]):
        cli = cli_json("device", "ik", "--position", ",".join(repr(float(x)) for x in q))
        alpha, status = model.ik(q)
        assert status == hapto.device.OK and cli["status"] == "ok"
        assert np.allclose(alpha, cli["alpha_rad"], rtol=1e-9, atol=1e-12)


def test_fk_of_ik_returns_every_point_of_the_workspace(model):
    p = grid(model)
    alpha, st = model.ik(p)
    assert st.shape == (len(p),) and (st == hapto.device.OK).all()
    q, st2 = model.fk(alpha)
    assert (st2 == hapto.device.OK).all()
    assert np.abs(q - p).max() < 1e-9


def test_many_poses_are_each_pose_alone(model):
    p = grid(model, n=3)
    alpha, _ = model.ik(p)
    many = [model.fk(alpha)[0], model.jacobian(alpha), model.gravity_torque(alpha),
            model.capability(p)]
    for i in range(len(p)):
        one = [model.fk(alpha[i])[0], model.jacobian(alpha[i]),
               model.gravity_torque(alpha[i]), model.capability(p[i])]
        for a, b in zip(many, one):
            assert np.array_equal(a[i], b)
    assert many[1].shape == (len(p), 3, 3) and many[3].shape == (len(p), 6)


def test_jacobian_is_the_derivative_of_fk(model):
    alpha, _ = model.ik(grid(model, n=4, shrink=0.8))
    J = model.jacobian(alpha)
    h = 1e-6
    for j in range(3):
        d = np.zeros(3)
        d[j] = h
        fd = (model.fk(alpha + d)[0] - model.fk(alpha - d)[0]) / (2 * h)
        assert np.abs(fd - J[:, :, j]).max() < 1e-6 * np.abs(J).max()


def test_gravity_torque_is_the_gradient_of_a_potential(model):
    # holding torques of a conservative load: dG_i/dalpha_j = dG_j/dalpha_i
    alpha, _ = model.ik(grid(model, n=3, shrink=0.8))
    h = 1e-5
    H = np.empty((len(alpha), 3, 3))
    for j in range(3):
        d = np.zeros(3)
        d[j] = h
        H[:, :, j] = (model.gravity_torque(alpha + d) - model.gravity_torque(alpha - d)) / (2 * h)
    G = model.gravity_torque(alpha)
    assert np.abs(G).max() > 0.01  # a load there is
    assert np.abs(H - H.transpose(0, 2, 1)).max() < 1e-5 * np.abs(H).max()


def test_capability_at_the_centre_is_the_reports(model, report):
    f = model.capability(model.workspace["centre_m"])
    assert f.shape == (6,) and hapto.device.AXES == tuple(report["capability_centre_n"])
    for k, name in enumerate(hapto.device.AXES):
        assert close(f[k], report["capability_centre_n"][name]), name


def test_statuses_and_nan_for_poses_without_a_result(model):
    p, st = model.fk([[np.nan, 0, 0], [0.1, 0.2, 0.3], [50.0, 0.0, 0.0]])
    assert st.dtype == np.int8
    assert hapto.device.STATUS[st[0]] == "not_finite"
    assert st[1] == hapto.device.OK and np.isfinite(p[1]).all()
    assert st[2] != hapto.device.OK and np.isnan(p[2]).all() and np.isnan(p[0]).all()
    alpha, st = model.ik([10.0, 0.0, 0.0])
    assert hapto.device.STATUS[int(st)] == "unreachable" and np.isnan(alpha).all()
    assert np.isnan(model.capability([10.0, 0.0, 0.0])).all()
    assert np.isnan(model.jacobian([np.inf, 0, 0])).all()


def test_numbers_of_any_real_dtype_are_accepted(model):
    ref = model.fk(np.array([0, 1, 0], dtype=np.float64))[0]
    for a in ([0, 1, 0], (0, 1, 0), np.array([0, 1, 0], dtype=np.int32),
              np.array([0, 1, 0], dtype=np.float32), np.array([[0, 1, 0]])[0]):
        assert np.array_equal(model.fk(a)[0], ref)
    # a strided view is read correctly
    big = np.zeros((4, 6))
    big[:, ::2] = [0.1, 0.2, 0.3]
    assert np.array_equal(model.fk(big[:, ::2])[0], np.tile(model.fk([0.1, 0.2, 0.3])[0], (4, 1)))
    assert model.fk(np.empty((0, 3)))[0].shape == (0, 3)


@pytest.mark.parametrize("method,arg", [("fk", "alpha"), ("ik", "p"), ("jacobian", "alpha"),
                                        ("gravity_torque", "alpha"), ("capability", "p")])
def test_wrong_inputs_raise_naming_the_argument(model, method, arg):
    f = getattr(model, method)
    for bad in ("abc", None, [1j, 0, 0], np.array([True, False, True]), ["a", "b", "c"],
                {"x": 1}):
        with pytest.raises(TypeError, match=arg):
            f(bad)
    for bad in ([1.0, 2.0], np.zeros((2, 2)), np.zeros((2, 3, 1)), 1.0, [[1, 2, 3], [1, 2]],
                np.zeros((1, 3)).T):
        with pytest.raises(ValueError, match=arg):
            f(bad)


def test_load_model_errors():
    with pytest.raises(TypeError, match="path"):
        hapto.device.load_model(3)
    with pytest.raises(hapto.InputError) as e:
        hapto.device.load_model("/nonexistent/model.yaml")
    assert e.value.file == "/nonexistent/model.yaml"
    cli = run_cli("device", "fk", "--alpha", "0,0,0", "--model", "/nonexistent/model.yaml",
                  expect=3)
    assert cli.stderr.strip() == "hapto: " + str(e.value)


def test_returned_arrays_own_their_memory():
    m = hapto.device.load_model()
    a = np.array([[0.1, 0.2, 0.3]] * 5)
    outs = [*m.fk(a), *m.ik(m.fk(a)[0]), m.jacobian(a), m.gravity_torque(a), m.capability(
        m.fk(a)[0])]
    expect = [o.copy() for o in outs]
    del m, a
    gc.collect()
    junk = [np.full((5, 3), 7.0) for _ in range(100)]  # reuse of freed memory would show
    for o, e in zip(outs, expect):
        assert o.flags.owndata and o.base is None
        assert np.array_equal(o, e, equal_nan=True)
    assert len(junk) == 100


def test_report_is_the_clis(model, report):
    r = model.report()
    assert list(r) == list(report)
    for k, v in report.items():
        if isinstance(v, dict):
            assert list(r[k]) == list(v), k
            for kk, vv in v.items():
                if isinstance(vv, list):
                    assert np.allclose(r[k][kk], vv, rtol=1e-9, atol=0), (k, kk)
                elif isinstance(vv, float):
                    assert close(r[k][kk], vv), (k, kk)
                else:
                    assert r[k][kk] == vv, (k, kk)
        elif isinstance(v, float):
            assert close(r[k], v), k
        else:
            assert r[k] == v, k
    assert r["geometry"] == model.geometry
