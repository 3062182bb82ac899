"""Reading the planner's inputs from files: a blanket cloud and a person description.

Every problem with a file raises ``InputError`` with one readable line naming the file.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from robe.geometry.pose import JOINTS, MEASUREMENTS


class InputError(ValueError):
    """A malformed, missing or inconsistent input file."""


def _finite(arr: np.ndarray, path: Path, what: str) -> np.ndarray:
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{path}: {what} has NaN or infinite values")
    return arr


def _readable(path: str | Path) -> Path:
    """``path`` if it names a file with something in it; else one line saying what it is."""
    path = Path(path)
    if not path.exists():
        raise InputError(f"{path}: no such file")
    if path.is_dir():
        raise InputError(f"{path}: is a folder, not a file")
    try:
        with path.open("rb") as f:
            empty = not f.read(1)
    except OSError as err:
        raise InputError(f"{path}: cannot be read: {err.strerror or err}") from err
    if empty:
        raise InputError(f"{path}: the file is empty")
    return path


#: A cloud in the bed frame lies over the mattress: most of its points within this margin (m)
#: of the mattress top's footprint, and between these heights.
BED_MARGIN = 0.5
HEIGHTS = (0.0, 2.0)


def check_on_bed(cloud: np.ndarray, path: str | Path = "the cloud") -> np.ndarray:
    """``cloud`` if at least half its points lie over the bed (the bed frame: x across the
    mattress, y along it, z up, metres, the mattress top at z = 0.58 centred on x = y = 0);
    else one line saying where it is, the commonest mistake being a camera-frame cloud."""
    from robe.geometry.bed import BED_X, BED_Y

    x, y, z = cloud[:, 0], cloud[:, 1], cloud[:, 2]
    over = (np.abs(x) <= BED_X + BED_MARGIN) & (np.abs(y) <= BED_Y + BED_MARGIN)
    over &= (z >= HEIGHTS[0]) & (z <= HEIGHTS[1])
    if over.mean() < 0.5:
        centre = np.round(np.median(cloud, axis=0), 2).tolist()
        raise InputError(
            f"{path}: the cloud is not on the bed (median point {centre} m); give it in the "
            "bed frame: x across the mattress, y along it, z up, metres, origin at the "
            "mattress centre's floor point (mattress top at z = 0.58)"
        )
    return cloud


def load_cloud(path: str | Path) -> np.ndarray:
    """An (N, 3) cloud in the bed frame (metres) from .npy, .npz (one array, or ``cloud``)
    or .ply (x, y, z vertex properties; ASCII or binary)."""
    path = _readable(path)
    suffix = path.suffix.lower()
    try:
        if suffix == ".npy":
            with path.open("rb") as f:
                arr = np.load(f, allow_pickle=False)
        elif suffix == ".npz":
            with path.open("rb") as f, np.load(f, allow_pickle=False) as data:
                keys = list(data.files)
                key = "cloud" if "cloud" in keys else (keys[0] if len(keys) == 1 else None)
                if key is None:
                    raise InputError(
                        f"{path}: expected one array or one named 'cloud', found {keys}"
                    )
                arr = data[key]
        elif suffix == ".ply":
            arr = _read_ply(path)
        else:
            raise InputError(f"{path}: unsupported cloud format {suffix!r} (.npy, .npz, .ply)")
    except InputError:
        raise
    except Exception as err:  # a damaged file: whatever numpy or zipfile raised
        raise InputError(f"{path}: cannot read it as {suffix}: {err}") from err
    arr = np.asarray(arr)
    if arr.ndim != 2 or arr.shape[1] != 3 or len(arr) == 0:
        raise InputError(f"{path}: the cloud must be an N x 3 array, got shape {arr.shape}")
    if not np.issubdtype(arr.dtype, np.number):
        raise InputError(f"{path}: the cloud must be numeric, got {arr.dtype}")
    return _finite(arr.astype(float), path, "the cloud")


_PLY_TYPES = {
    "char": "i1",
    "uchar": "u1",
    "short": "i2",
    "ushort": "u2",
    "int": "i4",
    "uint": "u4",
    "float": "f4",
    "double": "f8",
    "int8": "i1",
    "uint8": "u1",
    "int16": "i2",
    "uint16": "u2",
    "int32": "i4",
    "uint32": "u4",
    "float32": "f4",
    "float64": "f8",
}


def _read_ply(path: Path) -> np.ndarray:
    raw = path.read_bytes()
    end = raw.find(b"end_header")
    if not raw.startswith(b"ply") or end < 0:
        raise InputError(f"{path}: not a PLY file")
    header = raw[:end].decode("ascii", errors="replace").splitlines()
    body = raw[raw.index(b"\n", end) + 1 :]
    fmt, count, props, in_vertex = None, 0, [], False
    for line in header:
        words = line.split()
        if not words:
            continue
        if words[0] == "format":
            fmt = words[1]
        elif words[0] == "element":
            in_vertex = words[1] == "vertex"
            if in_vertex:
                count = int(words[2])
        elif words[0] == "property" and in_vertex:
            if words[1] == "list":
                raise InputError(f"{path}: list properties on vertices are not supported")
            if len(words) < 3 or words[1] not in _PLY_TYPES:
                raise InputError(f"{path}: unknown PLY property {' '.join(words[1:])!r}")
            props.append((words[2], _PLY_TYPES[words[1]]))
    names = [p[0] for p in props]
    if not {"x", "y", "z"} <= set(names):
        raise InputError(f"{path}: vertices need x, y and z properties, found {names}")
    if fmt == "ascii":
        rows = body.decode("ascii").split("\n")[:count]
        table = np.array([[float(v) for v in r.split()[: len(props)]] for r in rows])
        return table[:, [names.index(c) for c in "xyz"]]
    if fmt not in ("binary_little_endian", "binary_big_endian"):
        raise InputError(f"{path}: unknown PLY format {fmt!r}")
    order = "<" if fmt == "binary_little_endian" else ">"
    dtype = np.dtype([(n, order + t) for n, t in props])
    if len(body) < count * dtype.itemsize:
        raise InputError(f"{path}: truncated PLY ({count} vertices declared)")
    table = np.frombuffer(body, dtype=dtype, count=count)
    return np.stack([table[c].astype(float) for c in "xyz"], axis=1)


def load_person(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """(pose (28,), body (9,)) from a JSON file ``{"pose": [...28], "body": [...9]}``.

    ``pose`` may also be a mapping joint name -> [x, y] and ``body`` a mapping measurement
    name -> radius (names as ``robe.geometry.pose.JOINTS`` and ``robe.geometry.body.MEASUREMENTS``).
    """
    path = _readable(path)
    try:
        doc = json.loads(path.read_text())
    except (UnicodeDecodeError, json.JSONDecodeError) as err:
        raise InputError(f"{path}: not valid JSON: {err}") from err
    if not isinstance(doc, dict) or "pose" not in doc or "body" not in doc:
        raise InputError(
            f'{path}: expected an object with "pose" (28 numbers) and "body" (9 numbers)'
        )
    pose, body = doc["pose"], doc["body"]
    try:
        if isinstance(pose, dict):
            missing = [j for j in JOINTS if j not in pose]
            if missing:
                raise InputError(f"{path}: pose lacks joints {missing}")
            pose = [v for j in JOINTS for v in pose[j]]
        if isinstance(body, dict):
            missing = [m for m in MEASUREMENTS if m not in body]
            if missing:
                raise InputError(f"{path}: body lacks measurements {missing}")
            body = [body[m] for m in MEASUREMENTS]
        pose_arr = np.asarray(pose, dtype=float).reshape(-1)
        body_arr = np.asarray(body, dtype=float).reshape(-1)
    except (TypeError, ValueError) as err:
        if isinstance(err, InputError):
            raise
        raise InputError(f"{path}: pose and body must be numbers: {err}") from err
    if pose_arr.shape != (28,):
        raise InputError(f"{path}: pose must have 28 values (14 joints x 2), got {pose_arr.size}")
    if body_arr.shape != (9,):
        raise InputError(f"{path}: body must have 9 radii, got {body_arr.size}")
    _finite(pose_arr, path, "pose")
    _finite(body_arr, path, "body")
    if np.any(body_arr <= 0):
        raise InputError(f"{path}: body radii must be positive")
    return pose_arr, body_arr
