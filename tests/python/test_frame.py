# test_frame.py: Engine.frame(), the scene rendered off screen (EGL, surfaceless here): an
# (H, W, 3) uint8 array of many colours, the same pixels as the PNG `hapto capture` writes
# for the same scene state, different once the tool has moved, and bad cameras named.
import matplotlib.image
import numpy as np
import pytest

import hapto
from conftest import SOURCE_DIR, run_cli

DEFAULT = str(SOURCE_DIR / "scenes" / "default.yaml")


def test_the_frame_is_the_png_hapto_capture_writes(tmp_path):
    # capture's frames are at 0, 0.1, ..., 0.4 s: its last is the scene at 0.4 s
    run_cli("capture", DEFAULT, "--frames", 5, "--fps", 10, "--size", "320x240", "--out",
            tmp_path / "cap")
    png = matplotlib.image.imread(str(tmp_path / "cap" / "frame_000004.png"))[..., :3]
    png = np.round(png * 255).astype(np.uint8)
    e = hapto.Engine(DEFAULT)
    e.run(0.4)
    f = e.frame(width=320, height=240)
    assert f.shape == (240, 320, 3) and f.dtype == np.uint8 and f.flags.owndata
    assert len(np.unique(f.reshape(-1, 3), axis=0)) > 100  # not one colour: a scene
    assert np.array_equal(f, png)
    # the tool moves on (the scripted hand reaches the organ at 0.7 s): the picture changes
    e.run(0.6)
    g = e.frame(width=320, height=240)
    assert not np.array_equal(f, g)
    assert np.array_equal(g, e.frame(camera=0, width=320, height=240))  # the first camera


def test_bad_cameras_and_sizes():
    e = hapto.Engine(DEFAULT)
    with pytest.raises(ValueError, match="camera: the scene has no camera 'nope'"):
        e.frame(camera="nope")
    with pytest.raises(ValueError, match="camera"):
        e.frame(camera=99)
    with pytest.raises(TypeError, match="camera"):
        e.frame(camera=1.5)
    with pytest.raises(ValueError, match="width"):
        e.frame(width=4)
    with pytest.raises(TypeError, match="height"):
        e.frame(height="480")
