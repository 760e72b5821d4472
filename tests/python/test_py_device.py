# test_py_device.py: a device written in Python (hapto.Engine(scene, device=obj), virtual
# time): a spring plant pressed into the wall of scenes/wall.yaml feels the wall's
# stiffness, the plant's own equilibrium agrees, and whatever goes wrong in the device's
# code (an exception, a wrong shape, NaN) is a device fault with zero force, counted and
# kept in device_error, never a crash; Ctrl-C inside the device's code stops the run.
import math
import os
import signal

import numpy as np
import pytest

import hapto
from conftest import SOURCE_DIR

WALL = str(SOURCE_DIR / "scenes" / "wall.yaml")  # floor z = 0: K 2000 N/m, B 2 N s/m
K_WALL = 2000.0
OFFSET_Z = 0.01  # the scene's device workspace offset: device z = 0 is 1 cm above the floor


class Plant:
    """A handle along z, pulled by a spring k_s to a target below the floor:
    m z'' = F + k_s (target - z) - b z', integrated in advance(dt)."""

    def __init__(self, k_s=500.0, target=-0.02, m=0.1, b=5.0):
        self.z, self.v, self.f = 0.0, 0.0, 0.0
        self.k_s, self.target, self.m, self.b = k_s, target, m, b
        self.forces = []

    def read(self):
        return [0.0, 0.0, self.z], [0.0, 0.0, self.v]

    def write(self, force):
        self.f = force[2]
        self.forces.append(np.array(force))

    def advance(self, dt):
        for _ in range(10):
            a = (self.f + self.k_s * (self.target - self.z) - self.b * self.v) / self.m
            self.v += a * dt / 10
            self.z += self.v * dt / 10


@pytest.mark.parametrize("k_s", [200.0, 500.0, 1500.0])
def test_a_spring_plant_feels_the_walls_stiffness(k_s):
    p = Plant(k_s=k_s)
    e = hapto.Engine(WALL, device=p)
    e.run(2.0)
    tr, s = e.trace(), e.summary()
    assert s["device"] == "python" and s["device_faults"] == 0 and e.device_error is None
    depth = -tr["tool"][-1][2]  # below the floor [m]
    f = tr["force"][-1][2]
    assert depth > 0 and f / depth == pytest.approx(K_WALL, rel=1e-3)
    # the plant's equilibrium: K d = k_s (target - z), so d = k_s (0.02 - 0.01) / (K + k_s)
    assert depth == pytest.approx(k_s * (-p.target - OFFSET_Z) / (K_WALL + k_s), rel=1e-3)
    # what the device was sent is what the trace says it felt
    assert np.allclose(p.forces[-1], tr["force"][-1])
    assert len(p.forces) == s["ticks"]


class Faulty(Plant):
    def __init__(self, fail):
        super().__init__()
        self.fail, self.n = fail, 0

    def read(self):
        self.n += 1
        if 300 <= self.n < 400:
            if self.fail == "raise":
                raise RuntimeError("sensor unplugged")
            if self.fail == "shape":
                return [0.0, 0.0]
            if self.fail == "nan":
                return [0.0, 0.0, math.nan]
        return super().read()


@pytest.mark.parametrize("fail,message", [("raise", "sensor unplugged"),
                                          ("shape", "position"), ("nan", "not finite")])
def test_a_failing_device_is_a_fault_with_zero_force(fail, message):
    p = Faulty(fail)
    e = hapto.Engine(WALL, device=p)
    e.run(1.0)
    tr, s = e.trace(), e.summary()
    assert s["device_faults"] == 100 and e.device_errors == 100
    assert "device.read" in e.device_error and message in e.device_error
    assert (tr["force"][300:399] == 0).all() and np.abs(tr["force"][250]).max() > 0
    assert np.abs(tr["force"][-1]).max() > 0  # it recovers
    e.run(0.1)  # and the engine goes on


def test_write_and_advance_raising_do_not_crash():
    class Bad(Plant):
        def write(self, force):
            raise ValueError("motor driver off")

        def advance(self, dt):
            raise ZeroDivisionError

    e = hapto.Engine(WALL, device=Bad())
    e.run(0.2)
    assert e.device_errors > 0 and "device." in e.device_error


def test_ctrl_c_inside_the_device():
    class Interrupting(Plant):
        n = 0

        def read(self):
            self.n += 1
            if self.n == 50:
                os.kill(os.getpid(), signal.SIGINT)  # arrives in this Python code
            return super().read()

    e = hapto.Engine(WALL, device=Interrupting())
    with pytest.raises(KeyboardInterrupt):
        e.run(60.0)
    assert 0 < e.ticks < 1000 and e.summary()["stopped_by_signal"]


def test_not_a_device():
    class NoWrite:
        def read(self):
            return [0, 0, 0]

    with pytest.raises(TypeError, match="write"):
        hapto.Engine(WALL, device=NoWrite())
    with pytest.raises(TypeError, match="device"):
        hapto.Engine(WALL, device=object())
