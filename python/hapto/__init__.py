"""hapto: the haptic rendering engine, from Python (docs/python.md).

    import hapto
    m = hapto.device.load_model()           # the embedded delta7
    p, status = m.fk([0.1, 0.2, 0.3])       # one pose (3,) or many (N, 3)
    e = hapto.Engine("scenes/default.yaml")  # virtual time, the scene's simulated device
    e.run(1.0); e.trace()["force"]
    hapto.passivity.boundary(mass=0.1, damping=1.0)

Every hapto::InputError (a bad file) is raised as hapto.InputError with .file, .line,
.column and .field; wrong argument types raise TypeError, wrong shapes or values
ValueError, each naming the argument.
"""

import sys as _sys

from ._hapto import Engine, InputError, device, eval, passivity, read_recording, scene, touch

# `import hapto.device` (and `from hapto.scene import check`) as for a package's modules
for _m in (device, eval, passivity, scene):
    _sys.modules[__name__ + "." + _m.__name__.rsplit(".", 1)[-1]] = _m
del _m

__all__ = ["Engine", "InputError", "device", "eval", "passivity", "read_recording", "scene", "touch"]
__version__ = "@PROJECT_VERSION@"
