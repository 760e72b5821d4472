# conftest.py: what the Python suites share: the hapto program (the C++ results they are
# checked against), the source tree, and a scratch folder per test (pytest's tmp_path).
# CTest runs each test_*.py with PYTHONPATH=build/python and HAPTO_BIN set
# (python/CMakeLists.txt); by hand: PYTHONPATH=build/python HAPTO_BIN=build/bin/hapto
# python3 -m pytest -q tests/python
import json
import os
import pathlib
import signal
import subprocess
import threading
import time

import pytest

SOURCE_DIR = pathlib.Path(
    os.environ.get("HAPTO_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BINARY_DIR = pathlib.Path(os.environ.get("HAPTO_BINARY_DIR", SOURCE_DIR / "build"))
HAPTO_BIN = os.environ.get("HAPTO_BIN", str(BINARY_DIR / "bin" / "hapto"))


def run_cli(*args, expect=0):
    """The hapto program's result: (exit status, stdout, stderr)."""
    r = subprocess.run([HAPTO_BIN, *map(str, args)], capture_output=True, text=True,
                       timeout=600)
    if expect is not None:
        assert r.returncode == expect, (args, r.returncode, r.stderr)
    return r


def cli_json(*args, expect=0):
    """One JSON object the hapto program printed with --json."""
    return json.loads(run_cli(*args, "--json", expect=expect).stdout)


def close(a, b, rel=1e-9, abs_=1e-12):
    """The JSON writer keeps 10 significant digits: equal within that."""
    return abs(a - b) <= max(rel * max(abs(a), abs(b)), abs_)


def assert_ctrl_c_stops(call, under_way=lambda: True, within_s=0.2):
    """A SIGINT, sent once under_way() says the call has started, stops call() with
    KeyboardInterrupt within within_s seconds."""
    sent = []

    def interrupt():
        time.sleep(0.05)
        while not under_way():
            time.sleep(0.0005)
        sent.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)

    t = threading.Thread(target=interrupt)
    t.start()
    with pytest.raises(KeyboardInterrupt):
        call()
    caught = time.monotonic()
    t.join()
    assert caught - sent[0] < within_s


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE_DIR
