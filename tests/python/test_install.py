# test_install.py: `cmake --install` puts the package where the system python3 finds it:
# installed (the python component alone) into a scratch prefix, it imports from there with
# PYTHONPATH naming that folder, in a fresh interpreter, and the default prefix's folder is
# one the interpreter searches by itself.
import os
import pathlib
import subprocess
import sys
import sysconfig

from conftest import BINARY_DIR

SITE = os.environ.get("HAPTO_PYTHON_INSTALL_DIR", "")
CMAKE = os.environ.get("CMAKE_COMMAND", "cmake")


def test_install_to_a_prefix_imports(tmp_path):
    assert SITE, "HAPTO_PYTHON_INSTALL_DIR is set by CTest (python/CMakeLists.txt)"
    prefix = tmp_path / "prefix"
    subprocess.run([CMAKE, "--install", str(BINARY_DIR), "--component", "python", "--prefix",
                    str(prefix)], check=True, capture_output=True)
    site = prefix / SITE
    assert (site / "hapto" / "__init__.py").is_file()
    assert list((site / "hapto").glob("_hapto*.so"))
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(site)
    r = subprocess.run([sys.executable, "-c",
                        "import hapto; print(hapto.__file__); "
                        "print(hapto.device.load_model().fk([0.1, 0.2, 0.3]))"],
                       capture_output=True, text=True, env=env, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert pathlib.Path(r.stdout.splitlines()[0]).resolve().is_relative_to(site.resolve())
    assert "array(0, dtype=int8)" in r.stdout  # the status of a pose that is ok


def test_the_default_prefix_is_on_the_interpreters_path():
    # Debian's python3 searches /usr/local/lib/python3.X/dist-packages by itself
    site = pathlib.Path("/usr/local") / SITE
    search = [pathlib.Path(p) for p in sys.path if p]
    if "dist-packages" in sysconfig.get_path("platlib"):
        assert site in search, (site, search)
