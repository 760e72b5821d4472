# test_passivity.py: hapto.passivity.boundary against `hapto passivity --json` (the same
# keys and numbers), against the exact boundary of the delay-0 loop in closed form, and
# its arguments' errors.
import math

import pytest

import hapto
from conftest import cli_json, close


def same(py, cli, path=""):
    """py (the dict) equals cli (the JSON): the same keys, numbers within the JSON's digits."""
    assert list(py) == list(cli), path
    for k, v in cli.items():
        p = py[k]
        if isinstance(v, dict):
            same(p, v, path + "." + k)
        elif isinstance(v, float) or isinstance(p, float):
            assert close(float(p), float(v)), (path + "." + k, p, v)
        else:
            assert p == v, (path + "." + k, p, v)


@pytest.mark.parametrize("args,flags", [
    (dict(mass=1.0, damping=1.0), []),
    (dict(mass=0.1, damping=2.0, delay=2, wall_damping=0.5, coulomb=0.05, quantum=1e-5),
     ["--delay", 2, "--wall-damping", 0.5, "--coulomb", 0.05, "--quantum", 1e-5]),
    (dict(mass=0.2, damping=1.0, mode="wall", pc=True, duration=5.0),
     ["--mode", "wall", "--pc", "--duration", 5]),
])
def test_boundary_is_the_clis(args, flags):
    cli = cli_json("passivity", "--mass", args["mass"], "--damping", args["damping"], *flags)
    same(hapto.passivity.boundary(**args), cli)


def k_crit_delay_0(m, b, T):
    """The largest stable K of m x'' + b x' = -K x_k held for T (ZOH, no delay): the
    closed loop z^2 + (K n1 - 1 - a) z + (a + K n0) of G(z) = (n1 z + n0)/((z - 1)(z - a)),
    a = exp(-bT/m), stable while (Jury) a + K n0 < 1 and 1 + (1 + a) + a + K (n0 - n1) > 0."""
    a = math.exp(-b * T / m)
    tau = m / b
    n1 = (T - tau * (1 - a)) / b
    n0 = (tau * (1 - a) - a * T) / b
    return min((1 - a) / n0, 2 * (1 + a) / (n1 - n0))


@pytest.mark.parametrize("m,b,T", [(1.0, 1.0, 1e-3), (0.1, 2.0, 1e-3), (0.5, 5.0, 5e-4)])
def test_boundary_at_delay_0_is_the_closed_form(m, b, T):
    r = hapto.passivity.boundary(mass=m, damping=b, period=T)
    k = k_crit_delay_0(m, b, T)
    assert r["exact_linear_k_crit_n_per_m"] == pytest.approx(k, rel=1e-7)
    # measured by contact runs and bisection (to 0.1 %), near the exact boundary
    assert r["k_stable_max_n_per_m"] == pytest.approx(k, rel=0.02)
    assert not r["k_stable_capped"]
    # Colgate-Schenkel: K < 2 b / T with no wall damping
    assert r["colgate_bound_n_per_m"] == pytest.approx(2 * b / T, rel=1e-12)
    assert r["growth_at_0_9_k_stable_per_s"] < 0 < r["growth_at_1_1_k_stable_per_s"]


def test_bad_arguments_name_the_argument():
    ok = dict(mass=1.0, damping=1.0)
    for bad, err, name in [(dict(mass=-1.0), ValueError, "mass"),
                           (dict(mass="1"), TypeError, "mass"),
                           (dict(damping=math.nan), ValueError, "damping"),
                           (dict(period=0.0), ValueError, "period"),
                           (dict(delay=1.5), TypeError, "delay"),
                           (dict(delay=-1), ValueError, "delay"),
                           (dict(mode="one-sided"), ValueError, "mode"),
                           (dict(mode=1), TypeError, "mode"),
                           (dict(pc=1), TypeError, "pc"),
                           (dict(estimator="lowpass:x"), ValueError, "estimator"),
                           (dict(mass=True), TypeError, "mass")]:
        with pytest.raises(err, match=name):
            hapto.passivity.boundary(**{**ok, **bad})
    with pytest.raises(TypeError):
        hapto.passivity.boundary(1.0, 1.0)  # keywords only
    with pytest.raises(TypeError):
        hapto.passivity.boundary(mass=1.0)  # damping is required
