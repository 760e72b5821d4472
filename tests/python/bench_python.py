# bench_python.py: the speed figures of BENCHMARKS.md's "Python" section (not a test; run by
# hand from the source tree after building _hapto, hapto and bench_device):
#
#     PYTHONPATH=build/python /usr/bin/python3 tests/python/bench_python.py
#
# 1. hapto.passivity.boundary against the `hapto passivity --json` process for the same
#    case, interleaved in one run, medians (the process's time includes its start-up);
# 2. m.fk over 1,000,000 poses against the same FK with the joint-limit check in C++
#    (bench_device's BM_ForwardKinematicsWithLimits, per call, times 1,000,000), medians.
import json
import os
import statistics
import subprocess
import sys
import time

import numpy as np

import hapto

BIN = os.environ.get("HAPTO_BINARY_DIR", "build") + "/bin"
REPEATS = 11


def boundary(case, flags):
    py, cli = [], []
    for _ in range(REPEATS):
        t = time.perf_counter()
        hapto.passivity.boundary(**case)
        py.append(time.perf_counter() - t)
        t = time.perf_counter()
        subprocess.run([BIN + "/hapto", "passivity", *map(str, flags), "--json"], check=True,
                       capture_output=True)
        cli.append(time.perf_counter() - t)
    return statistics.median(py), statistics.median(cli)


def fk():
    m = hapto.device.load_model()
    rng = np.random.default_rng(1)
    centre = m.workspace["centre_m"]
    alpha, ok = m.ik(centre + rng.uniform(-0.03, 0.03, (1_000_000, 3)))
    alpha = alpha[ok == hapto.device.OK]
    alpha = np.resize(alpha, (1_000_000, 3))
    times = []
    for _ in range(7):
        t = time.perf_counter()
        m.fk(alpha)
        times.append(time.perf_counter() - t)
    r = subprocess.run([BIN + "/bench_device", "--benchmark_filter=BM_ForwardKinematicsWithLimits$",
                        "--benchmark_repetitions=7", "--benchmark_format=json"],
                       check=True, capture_output=True, text=True)
    runs = [b for b in json.loads(r.stdout)["benchmarks"] if b.get("run_type") == "iteration"]
    per_call_ns = statistics.median(b["real_time"] for b in runs)  # ns (the bench's unit)
    return statistics.median(times), per_call_ns * 1e6 * 1e-9


def main():
    print("python", sys.version.split()[0], "numpy", np.__version__)
    for case, flags in [
        (dict(mass=1.0, damping=1.0), ["--mass", 1, "--damping", 1]),
        (dict(mass=0.1, damping=2.0, delay=2), ["--mass", 0.1, "--damping", 2, "--delay", 2]),
    ]:
        py, cli = boundary(case, flags)
        print("boundary %s: python %.1f ms, CLI process %.1f ms, ratio %.2f"
              % (case, 1e3 * py, 1e3 * cli, py / cli))
    py, cpp = fk()
    print("fk 1e6 poses: python %.1f ms, C++ %.1f ms, ratio %.2f" % (1e3 * py, 1e3 * cpp, py / cpp))


if __name__ == "__main__":
    main()
