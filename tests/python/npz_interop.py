#!/usr/bin/env python3
"""numpy side of the motion-file interop tests.

  npz_interop.py check FILE T E   assert think2sing's motion file has the documented keys/shapes/dtypes
  npz_interop.py write FILE       write a motion file the numpy way: float64, compressed, no optional keys
"""
import sys

import numpy as np


def check(path, t, e):
    m = np.load(path, allow_pickle=False)
    keys = set(m.files)
    need = {"expression", "jaw_pose", "neck_pose", "global_pose", "fps", "head_model"}
    assert need <= keys, f"missing keys: {need - keys}"
    assert m["expression"].dtype == np.float32 and m["expression"].shape == (t, e), m["expression"].shape
    for k in ("jaw_pose", "neck_pose", "global_pose"):
        assert m[k].dtype == np.float32 and m[k].shape == (t, 3), (k, m[k].dtype, m[k].shape)
    assert m["fps"].shape == () and float(m["fps"]) == 30.0, m["fps"]
    assert str(m["head_model"]) == "t2s-head-v1", m["head_model"]
    names = m["expression_names"]
    assert names.shape == (e,) and names.dtype.kind == "U", names.dtype
    assert names[0] == "browDownLeft", names[0]
    # Values written by the C++ test: expression[i, j] = i * 0.01 + j, jaw[i] = (0.1 * i, 0, 0)
    i, j = np.meshgrid(np.arange(t), np.arange(e), indexing="ij")
    assert np.allclose(m["expression"], i * 0.01 + j, atol=1e-5)
    assert np.allclose(m["jaw_pose"][:, 0], 0.1 * np.arange(t), atol=1e-6)


def write(path):
    t = 7
    expr = np.arange(t * 5, dtype=np.float64).reshape(t, 5) * 0.5
    jaw = np.zeros((t, 3), dtype=np.float64)
    jaw[:, 0] = np.linspace(0.0, 0.3, t)
    neck = np.tile(np.array([0.1, -0.2, 0.05]), (t, 1))
    np.savez_compressed(path, expression=expr, jaw_pose=jaw, neck_pose=neck, fps=np.float64(25.0))


if __name__ == "__main__":
    if sys.argv[1] == "check":
        check(sys.argv[2], int(sys.argv[3]), int(sys.argv[4]))
    elif sys.argv[1] == "write":
        write(sys.argv[2])
    else:
        sys.exit("unknown mode")
    print("ok")
