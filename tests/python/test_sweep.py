# test_sweep.py: hapto.passivity.sweep against `hapto passivity sweep --json` (the same rows,
# measured and exact boundaries and runs, for the K-delay and the K-B map), the map's edge
# at delay 0 against the exact boundary in closed form (and each cell's stability against
# it), the arrays' shapes and axes, and bad arguments named.
import numpy as np
import pytest

import hapto
from conftest import assert_ctrl_c_stops, cli_json, close
from test_passivity import k_crit_delay_0

PLANT = dict(mass=0.1, damping=1.0, duration=2.0)
FLAGS = ["--mass", 0.1, "--damping", 1.0, "--duration", 2, "--k-count", 7, "--b-count", 4,
         "--max-delay", 3]


@pytest.fixture(scope="module")
def cli():
    return cli_json("passivity", "sweep", *FLAGS)


@pytest.mark.parametrize("which,key", [("k_delay", "k_delay_map"), ("k_b", "k_b_map")])
def test_sweep_is_the_clis(cli, which, key):
    py = hapto.passivity.sweep(map=which, k_count=7, b_count=4, max_delay=3, **PLANT)
    c = cli[key]
    rows, cells = c["rows"], c["k_cells"]
    assert py["growth_per_s"].shape == py["stable"].shape == (rows, cells)
    assert py["stable"].dtype == bool and py["growth_per_s"].flags.owndata
    assert py["row_values"].shape == (rows,) and py["k_n_per_m"].shape == (cells,)
    assert py["runs"] == c["runs"]
    for k in ("row_values", "k_stable_max_n_per_m", "exact_linear_k_crit_n_per_m"):
        assert len(py[k]) == len(c[k]) and all(close(a, b) for a, b in zip(py[k], c[k])), k
    # a cell is stable where its growth is negative, and K grows along the columns
    assert np.array_equal(py["stable"], py["growth_per_s"] < 0)
    assert (np.diff(py["k_n_per_m"]) > 0).all()


@pytest.mark.parametrize("m,b,T", [(0.1, 1.0, 1e-3), (1.0, 2.0, 5e-4)])
def test_the_delay_0_edge_is_the_exact_boundary(m, b, T):
    py = hapto.passivity.sweep(mass=m, damping=b, period=T, duration=3.0, k_count=12,
                               max_delay=2)
    assert list(py["row_values"]) == [0.0, 1.0, 2.0]
    exact = k_crit_delay_0(m, b, T)
    assert py["exact_linear_k_crit_n_per_m"][0] == pytest.approx(exact, rel=1e-6)
    assert py["k_stable_max_n_per_m"][0] == pytest.approx(exact, rel=2e-3)
    # on that edge every cell clear of the boundary is stable below it and grows above it
    k, s = py["k_n_per_m"], py["stable"][0]
    clear = np.abs(k / exact - 1) > 0.05
    assert np.array_equal(s[clear], k[clear] < exact)
    # and the boundary falls with the delay
    assert (np.diff(py["k_stable_max_n_per_m"]) < 0).all()


def test_bad_arguments():
    with pytest.raises(ValueError, match="map"):
        hapto.passivity.sweep(map="k_x", **PLANT)
    with pytest.raises(ValueError, match="k_count"):
        hapto.passivity.sweep(k_count=0, **PLANT)
    with pytest.raises(TypeError, match="max_delay"):
        hapto.passivity.sweep(max_delay=1.5, **PLANT)
    with pytest.raises(ValueError, match="passivity.sweep: mass"):
        hapto.passivity.sweep(mass=-1.0, damping=1.0)
    with pytest.raises(TypeError, match="damping"):
        hapto.passivity.sweep(mass=1.0)
    with pytest.raises(TypeError, match="stiffnes"):
        hapto.passivity.sweep(stiffnes=1.0, **PLANT)


def test_ctrl_c_stops_it():
    # about 2 s of work: it finishes in the background, and the exit waits for it
    assert_ctrl_c_stops(lambda: hapto.passivity.sweep(mass=1.0, damping=1.0, duration=60.0,
                                                      k_count=20, max_delay=10, threads=1))
