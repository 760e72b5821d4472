# test_eval.py: hapto.eval.gravity/static/tracking(quick=True) against `hapto experiment
# ... --quick --json` (the same keys in the same order, the same numbers: the simulated
# device repeats), the curves against the figures they give (the Fig. 10 load, the static
# maxima, the tracking errors), and bad devices named.
import numpy as np
import pytest

import hapto
from conftest import cli_json, close


def same(py, cli, path=""):
    """py equals the CLI's JSON value: the same keys in order, numbers within its digits."""
    if isinstance(cli, dict):
        assert list(py)[:len(cli)] == list(cli), path  # the curves follow the CLI's keys
        for k in cli:
            same(py[k], cli[k], path + "." + k)
    elif isinstance(cli, list):
        assert len(py) == len(cli), path
        for i, (a, b) in enumerate(zip(py, cli)):
            same(a, b, "%s[%d]" % (path, i))
    elif isinstance(cli, float):
        assert close(float(py), cli), (path, py, cli)
    else:
        assert py == cli, path


@pytest.mark.parametrize("which", ["gravity", "static", "tracking"])
def test_quick_is_the_clis(which):
    cli = cli_json("experiment", which, "--quick")
    py = getattr(hapto.eval, which)(quick=True)
    same(py, cli)
    if which == "gravity":
        assert len(py["points"]) == 9 and py["points"][0]["position_m"].shape == (3,)
        t, fz = py["fig10_t_s"], py["fig10_fz_n"]
        assert t.shape == fz.shape and (np.diff(t) > 0).all()
        # before compensation (the first half of the quick run) the sensor carries the
        # load the CLI reports; after it, almost nothing
        settle = t[-1] / 3  # quick: settle 0.5 s of 1.5 s
        assert -fz[(t > settle / 2) & (t <= settle)].mean() == pytest.approx(
            py["fig10_load_n"], rel=1e-3)
        assert abs(fz[t > 2 * settle]).mean() < 0.02 * py["fig10_load_n"]
        assert py["mean_residual_identified_n"] < py["mean_residual_n"]
    else:
        assert list(py["axes"]) == ["x", "y", "z"]
        for a, c in py["axes"].items():
            assert c["t_s"].shape == c["command_n"].shape == c["measured_n"].shape
            err = np.abs(c["measured_n"] - c["command_n"])
            if which == "tracking":  # the errors the CLI reports are the curves'
                assert close(err.max(), py["max_error_n"][a], rel=1e-9)
                assert close(np.sqrt((err ** 2).mean()), py["rms_error_n"][a], rel=1e-9)
        if which == "static":  # the ramps reach the maximum forces the CLI reports
            f = py["max_continuous_force_n"]
            for a, c in py["axes"].items():
                assert c["measured_n"].max() == pytest.approx(f["+" + a], rel=0.03)
                assert -c["measured_n"].min() == pytest.approx(f["-" + a], rel=0.03)


def test_bad_devices():
    with pytest.raises(ValueError, match="eval.static: device: .*'ideal'"):
        hapto.eval.static(device="ideal", quick=True)
    with pytest.raises(ValueError, match="eval.gravity: device"):
        hapto.eval.gravity(device="nonsense", quick=True)
    with pytest.raises(TypeError, match="quick"):
        hapto.eval.tracking(quick=1)
    with pytest.raises(TypeError, match="device"):
        hapto.eval.tracking(device=None)
