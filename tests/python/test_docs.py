# test_docs.py: the tutorial of docs/python.md runs as written and draws its two plots.
import os
import re
import subprocess
import sys

from conftest import SOURCE_DIR


def test_the_tutorial_runs_and_plots(tmp_path):
    text = (SOURCE_DIR / "docs" / "python.md").read_text()
    code = re.search(r"```python\n(.*?)```", text, re.S).group(1)
    (tmp_path / "scenes").symlink_to(SOURCE_DIR / "scenes")  # its paths are the repo's
    (tmp_path / "tutorial.py").write_text(code)
    r = subprocess.run([sys.executable, "tutorial.py"], cwd=tmp_path, capture_output=True,
                       text=True, env=os.environ, timeout=300)
    assert r.returncode == 0, r.stderr
    for png in ("force.png", "k_delay.png"):
        data = (tmp_path / png).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10000, png
    assert " ok" in r.stdout.splitlines()[0]
