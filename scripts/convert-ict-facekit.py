#!/usr/bin/env python3
"""Convert ICT-FaceKit's FaceXModel (MIT, USC ICT) into think2sing's compact head file.

    scripts/convert-ict-facekit.py ICT-FaceKit/FaceXModel -o assets/heads/ict-facekit.t2shead

Reads generic_neutral_mesh.obj and the 53 ARKit-named expression OBJs, and writes one binary the
program loads (head/ict-head.h; format in docs/HEAD.md):

    "T2SHEAD1"  uint32 json_bytes  JSON header  raw little-endian arrays (each at its header offset)

Conversion: centimetres -> metres, translated so that the eyeball centres sit where t2s-head-v1's
eye joints are (the cameras of render/ frame both heads alike); the overlay meshes made for Unreal's
eye shaders (lacrimal fluid, eye blend, eye occlusion) are dropped; quads split into triangles; each
vertex labelled with its part (skin, lips, mouth socket, gums and tongue, teeth, sclera, iris, pupil,
lashes); the expression shapes renamed to ARKit's spelling (mouthSmile_L -> mouthSmileLeft), the
split pairs browInnerUp_L/_R and cheekPuff_L/_R summed into ARKit's single browInnerUp and cheekPuff;
each shape stored sparse (the vertices it moves by more than 0.01 mm) as int16 triples with one
scale per shape. Needs numpy only. Deterministic: the same input gives the same bytes.
"""
import argparse
import json
import os
import struct
import sys

import numpy as np

MAGIC = b"T2SHEAD1"
# Geometry ranges of the ICT model (README, "Face Model Topology"), inclusive vertex indices.
RANGES = {
    "face": (0, 9408), "head_neck": (9409, 11247), "mouth_socket": (11248, 13293),
    "eye_socket_left": (13294, 13677), "eye_socket_right": (13678, 14061),
    "gums_tongue": (14062, 17038), "teeth": (17039, 21450),
    "sclera_left": (21451, 22220), "iris_left": (22221, 23020),
    "sclera_right": (23021, 23790), "iris_right": (23791, 24590),
    "overlay": (24591, 25350),  # lacrimal fluid, eye blend, eye occlusion (both sides)
    "lashes": (25351, 26718),
}
# Part ids written per vertex (docs/HEAD.md lists the same table).
PARTS = ["skin", "lips", "mouth_socket", "gums_tongue", "teeth", "sclera", "iris", "pupil", "lashes", "eye_socket"]
# Multi-PIE 68 landmarks on the generic mesh (README, "Facial Landmarks"), iBUG order.
LANDMARKS = [1225, 1888, 1052, 367, 1719, 1722, 2199, 1447, 966, 3661, 4390, 3927, 3924, 2608, 3272, 4088, 3443,
             268, 493, 1914, 2044, 1401, 3615, 4240, 4114, 2734, 2509, 978, 4527, 4942, 4857, 1140, 2075, 1147,
             4269, 3360, 1507, 1542, 1537, 1528, 1518, 1511, 3742, 3751, 3756, 3721, 3725, 3732, 5708, 5695, 2081,
             0, 4275, 6200, 6213, 6346, 6461, 5518, 5957, 5841, 5702, 5711, 5533, 6216, 6207, 6470, 5517, 5966]
# t2s-head-v1's eye joints (world, metres): where the eyeball centres go.
T2S_EYE_CENTRE = np.array([0.0, 0.0268, 0.0523])
MIN_DELTA_M = 1e-5


def read_obj(path, want_faces):
    verts, faces = [], []
    with open(path, encoding="ascii") as f:
        for line in f:
            if line.startswith("v "):
                verts.append(line.split()[1:4])
            elif want_faces and line.startswith("f "):
                faces.append([int(t.split("/")[0]) - 1 for t in line.split()[1:]])
    return np.asarray(verts, dtype=np.float64), faces


def arkit_name(ict):
    if ict.endswith("_L"):
        return ict[:-2] + "Left"
    if ict.endswith("_R"):
        return ict[:-2] + "Right"
    return ict


def in_range(i, name):
    a, b = RANGES[name]
    return a <= i <= b


def label_parts(v, keep):
    part = np.zeros(len(v), dtype=np.uint8)
    for name, pid in [("mouth_socket", 2), ("gums_tongue", 3), ("teeth", 4), ("sclera_left", 5), ("sclera_right", 5),
                      ("iris_left", 6), ("iris_right", 6), ("lashes", 8), ("eye_socket_left", 9),
                      ("eye_socket_right", 9)]:
        a, b = RANGES[name]
        part[a:b + 1] = pid
    # Irises and pupils: the iris vertices, and the sclera's clear cornea over them (the kit's sclera
    # is a whole ball, shaded see-through in front in Unreal), coloured as what shows through: iris
    # within the iris radius of each eye's optical axis (through the eyeball centre and the iris'
    # front-most point), pupil inside 42 % of it.
    for side in ("left", "right"):
        ia, ib = RANGES["iris_" + side]
        sa, sb = RANGES["sclera_" + side]
        centre = (v[sa:ib + 1].min(0) + v[sa:ib + 1].max(0)) / 2
        axis = v[ia:ib + 1][np.argmax(v[ia:ib + 1, 2])] - centre
        axis /= np.linalg.norm(axis)

        def radial(points):
            rel = points - centre
            return np.linalg.norm(rel - np.outer(rel @ axis, axis), axis=1), rel @ axis

        iris_r, _ = radial(v[ia:ib + 1])
        radius = iris_r.max()
        part[ia:ib + 1][iris_r < 0.42 * radius] = 7
        sclera_r, ahead = radial(v[sa:sb + 1])
        cornea = (sclera_r < radius) & (ahead > 0)
        part[sa:sb + 1][cornea] = 6
        part[sa:sb + 1][cornea & (sclera_r < 0.42 * radius)] = 7
    # Lips: the face vertices inside the outer lip contour (landmarks 48-59) seen from the front,
    # and in front of the mouth corners.
    contour = v[LANDMARKS[48:60], :2]
    face = np.arange(RANGES["face"][0], RANGES["face"][1] + 1)
    inside = np.zeros(len(face), dtype=bool)
    x, y = v[face, 0], v[face, 1]
    for k in range(len(contour)):  # even-odd rule
        (x0, y0), (x1, y1) = contour[k], contour[(k + 1) % len(contour)]
        crosses = (y0 > y) != (y1 > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            xi = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
        inside ^= crosses & (x < xi)
    front = v[face, 2] > min(v[LANDMARKS[48], 2], v[LANDMARKS[54], 2]) - 0.3
    part[face[inside & front]] = 1
    return part[keep]


def tongue_out(neutral, jaw_open, keep):
    """ARKit's tongueOut, which the kit lacks, made here: the tongue (the gums-and-tongue vertices
    that jawOpen moves with the lower jaw, at least 4 mm from every tooth and inside the lower
    arch) slides forward by up to 16 mm at the tip and 5 mm down, fading to nothing at its root
    and towards its sides. Metres, over the kept vertices."""
    a, b = RANGES["gums_tongue"]
    ids = np.arange(a, b + 1)
    teeth = neutral[RANGES["teeth"][0]:RANGES["teeth"][1] + 1]
    near_tooth = np.full(len(ids), np.inf)
    for k in range(0, len(ids), 256):  # nearest tooth vertex, in blocks
        diff = neutral[ids[k:k + 256], None, :] - teeth[None, :, :]
        near_tooth[k:k + 256] = np.sqrt((diff ** 2).sum(-1)).min(1)
    lower = np.linalg.norm(jaw_open[new_rows(ids, keep)], axis=1) > 0.003
    p = neutral[ids]
    tongue = lower & (near_tooth > 0.4) & (np.abs(p[:, 0]) < 2.6)
    z0, z1 = p[tongue, 2].min(), p[tongue, 2].max()
    t = np.clip((p[:, 2] - z0) / (z1 - z0), 0.0, 1.0)
    w = t * t * (3 - 2 * t) * np.clip(1.0 - (p[:, 0] / 2.6) ** 2, 0.0, 1.0) * tongue
    d = np.zeros((len(neutral), 3))
    d[ids, 2] = 1.6 * w
    d[ids, 1] = -0.5 * w
    return d[keep] / 100.0


def new_rows(ids, keep):
    """Rows of the kept-vertex arrays for original vertex ids (all kept)."""
    return np.cumsum(keep)[ids] - 1


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("model_dir", help="ICT-FaceKit's FaceXModel folder")
    ap.add_argument("-o", "--output", required=True)
    args = ap.parse_args()

    neutral, faces = read_obj(os.path.join(args.model_dir, "generic_neutral_mesh.obj"), True)
    with open(os.path.join(args.model_dir, "vertex_indices.json"), encoding="utf-8") as f:
        ict_names = json.load(f)["expressions"]
    num_all = len(neutral)
    if num_all != 26719:
        sys.exit(f"error: {args.model_dir}: the neutral mesh has {num_all} vertices, ICT-FaceKit's has 26719")

    # Faces kept: all but the overlays and the lower lashes (opaque strips under the eye read as a
    # painted line); vertices kept: those the kept faces use.
    lash_split = []  # each eye's height: lash strips below it are the lower lashes
    for side in ("left", "right"):
        a, b = RANGES["sclera_" + side]
        lash_split.append((neutral[a:b + 1, 1].min() + neutral[a:b + 1, 1].max()) / 2)

    def kept(f):
        if in_range(f[0], "overlay"):
            return False
        return not (in_range(f[0], "lashes") and neutral[f, 1].mean() < lash_split[0 if neutral[f[0], 0] > 0 else 1])

    faces = [f for f in faces if kept(f)]
    keep = np.zeros(num_all, dtype=bool)
    for f in faces:
        keep[f] = True
    new_index = np.full(num_all, -1, dtype=np.int64)
    new_index[keep] = np.arange(keep.sum())

    eyes = neutral[RANGES["sclera_left"][0]:RANGES["iris_right"][1] + 1]
    eye_centre_cm = np.array([0.0, (eyes[:, 1].min() + eyes[:, 1].max()) / 2, (eyes[:, 2].min() + eyes[:, 2].max()) / 2])
    offset = T2S_EYE_CENTRE - eye_centre_cm / 100.0
    positions = neutral[keep] / 100.0 + offset

    tris = []
    for f in faces:
        idx = [int(new_index[i]) for i in f]
        tris.append(idx[:3])
        if len(idx) == 4:
            tris.append([idx[0], idx[2], idx[3]])
        if in_range(f[0], "lashes"):  # strips seen from both sides: the back copy, wound the other way
            tris.append(idx[:3][::-1])
            if len(idx) == 4:
                tris.append([idx[0], idx[3], idx[2]])
    tris = np.asarray(tris, dtype=np.uint32)

    part = label_parts(neutral, keep)

    deltas = {}
    for name in ict_names:
        shape, _ = read_obj(os.path.join(args.model_dir, name + ".obj"), False)
        if shape.shape != neutral.shape:
            sys.exit(f"error: {name}.obj has {len(shape)} vertices, the neutral mesh {num_all}")
        d = (shape - neutral)[keep] / 100.0
        key = name[:-2] if name in ("browInnerUp_L", "browInnerUp_R", "cheekPuff_L", "cheekPuff_R") else arkit_name(name)
        deltas[key] = deltas[key] + d if key in deltas else d

    deltas["tongueOut"] = tongue_out(neutral, deltas["jawOpen"], keep)

    header = {"format": "t2s-head", "version": 1, "id": "ict-facekit", "source": "ICT-FaceKit (USC ICT, MIT licence)",
              "num_vertices": int(len(positions)), "parts": PARTS, "arrays": [], "expressions": [],
              "landmarks": [int(new_index[i]) for i in LANDMARKS]}
    blobs = []
    offset_bytes = 0

    def add(name, arr):
        nonlocal offset_bytes
        arr = np.ascontiguousarray(arr)
        raw = arr.astype(arr.dtype.newbyteorder("<")).tobytes()
        pad = (-offset_bytes) % 8
        blobs.append(b"\0" * pad)
        offset_bytes += pad
        header["arrays"].append({"name": name, "dtype": arr.dtype.name, "shape": list(arr.shape),
                                 "offset": offset_bytes, "bytes": len(raw)})
        blobs.append(raw)
        offset_bytes += len(raw)

    add("positions", positions.astype(np.float32))
    add("faces", tris)
    add("parts", part)
    for name in sorted(deltas):
        d = deltas[name]
        moved = np.nonzero(np.linalg.norm(d, axis=1) > MIN_DELTA_M)[0]
        scale = float(np.abs(d[moved]).max()) / 32767.0 if len(moved) else 1.0
        add(name + ".indices", moved.astype(np.uint32))
        add(name + ".deltas", np.round(d[moved] / scale).astype(np.int16))
        header["expressions"].append({"name": name, "scale": scale, "vertices": int(len(moved))})

    text = json.dumps(header, separators=(",", ":"), sort_keys=True).encode("utf-8")
    tmp = args.output + ".tmp"
    with open(tmp, "wb") as f:
        f.write(MAGIC + struct.pack("<I", len(text)) + text)
        for b in blobs:
            f.write(b)
    os.replace(tmp, args.output)
    total = os.path.getsize(args.output)
    print(f"{args.output}: {len(positions)} vertices, {len(tris)} triangles, {len(deltas)} expressions, "
          f"{total / 1e6:.2f} MB", file=sys.stderr)


if __name__ == "__main__":
    main()
