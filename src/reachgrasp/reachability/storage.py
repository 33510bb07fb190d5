"""Reachability maps in memory and on disk (the ``.reach`` file format).

File format "reachgrasp-reachability", ``format_version`` 2 (version 1 files, which have no
``joint_alternatives``, are still read): a ZIP container (readable by any zip tool; a member is
stored with deflate where that makes it at least a quarter smaller, uncompressed otherwise:
the joint values barely compress, and inflating them was most of a load) holding

* ``header.json`` -- UTF-8 JSON object::

      {"format": "reachgrasp-reachability", "format_version": 2,
       "spec": GridSpec.to_dict(), "robot": str, "model_hash": str,
       "joint_names": [str], "fixtures": [shape dicts], "build": {...}, "timings": {...},
       "sdf_info": {...},
       "arrays": {NAME: {"member": "NAME.npy", "dtype": str, "shape": [int],
                         "sha256": hex digest of the member's bytes}},
       "header_sha256": hex digest of the rest of the header}

* one ``NAME.npy`` member (numpy ``.npy`` format) per array: ``reachable`` (bool, grid shape,
  C order), ``joint_indices`` (int64, flat C-order cell indices), ``joint_values`` (float32,
  ``len(joint_indices) x dof``, radians / metres per joint), ``joint_alternatives`` (float32,
  ``len(joint_indices) x A x dof``: up to ``A`` further arm configurations per cell, NaN rows
  where there are fewer; version 2) and, when present, ``sdf`` (float32, grid shape, SDF
  units, see :mod:`reachgrasp.reachability.sdf`).

Positions are metres and angles radians in the grid's robot frame (``spec.frame``), for the
reachability link ``spec.link``. ``save`` writes atomically with the umask's permissions
(:func:`reachgrasp.fileio.atomic_write`). ``load`` checks the format name, version, header
checksum and metadata types, members, dtypes, shapes and checksums, and that the arrays agree
(:mod:`reachgrasp.reachability.header`), and optionally the robot name and model hash; every
failure is a one-line :class:`~reachgrasp.errors.FileFormatError`.
"""

from __future__ import annotations

import dataclasses
import hashlib
import io
import json
import zipfile
import zlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from reachgrasp.errors import FileFormatError, InputError
from reachgrasp.fileio import atomic_write, jsonable
from reachgrasp.reachability.field import ReachabilityField
from reachgrasp.reachability.grid import GridSpec
from reachgrasp.reachability.header import (
    DIGEST_KEY,
    check_arrays,
    check_digest,
    check_metadata,
    header_digest,
)
from reachgrasp.reachability.sdf import compute_sdf

__all__ = ["ReachabilityMap", "save", "load", "read_header", "FORMAT_NAME", "FORMAT_VERSION"]

FORMAT_NAME = "reachgrasp-reachability"
FORMAT_VERSION = 2
_READABLE_VERSIONS = (1, 2)
_HEADER = "header.json"
_DTYPES = {"reachable": "bool", "joint_indices": "int64", "joint_values": "float32",
           "joint_alternatives": "float32", "sdf": "float32"}


@dataclass
class ReachabilityMap:
    """A 6-D binary reachability space with optional SDF and per-cell IK solutions.

    ``joint_values[i]`` is the arm configuration of cell ``joint_indices[i]`` found first;
    ``joint_alternatives[i]`` ``(A, dof)`` holds further, different configurations of the same
    cell (NaN rows where there are fewer; ``A = 0`` for maps without them).
    """

    spec: GridSpec
    reachable: np.ndarray
    sdf: np.ndarray | None = None
    sdf_info: dict = field(default_factory=dict)
    joint_indices: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    joint_values: np.ndarray = field(default_factory=lambda: np.zeros((0, 0), np.float32))
    joint_names: list[str] = field(default_factory=list)
    joint_alternatives: np.ndarray = field(
        default_factory=lambda: np.zeros((0, 0, 0), np.float32))
    robot: str = ""
    model_hash: str = ""
    fixtures: list[dict] = field(default_factory=list)
    build: dict = field(default_factory=dict)
    timings: dict = field(default_factory=dict)

    def __post_init__(self):
        shape = self.spec.shape
        r = np.asarray(self.reachable)
        if r.shape != shape:
            raise InputError(f"reachable has shape {r.shape}, grid is {shape}")
        self.reachable = np.ascontiguousarray(r, dtype=bool)
        if self.sdf is not None:
            s = np.asarray(self.sdf)
            if s.shape != shape:
                raise InputError(f"sdf has shape {s.shape}, grid is {shape}")
            self.sdf = np.ascontiguousarray(s, dtype=np.float32)
        ji = np.asarray(self.joint_indices, dtype=np.int64).ravel()
        jv = np.asarray(self.joint_values, dtype=np.float32)
        if jv.size == 0 and len(ji) == 0:
            jv = jv.reshape(0, len(self.joint_names))
        if jv.ndim != 2 or jv.shape[0] != len(ji):
            raise InputError(f"joint_values must be (len(joint_indices), dof); got {jv.shape} "
                             f"for {len(ji)} indices")
        if self.joint_names and jv.shape[1] != len(self.joint_names):
            raise InputError(f"joint_values has {jv.shape[1]} columns but "
                             f"{len(self.joint_names)} joint names")
        if len(ji) and (ji.min() < 0 or ji.max() >= self.spec.n_cells):
            raise InputError("joint_indices out of the grid's flat index range")
        ja = np.asarray(self.joint_alternatives, dtype=np.float32)
        if ja.size == 0 and (ja.ndim != 3 or ja.shape[0] != len(ji) or ja.shape[2] != jv.shape[1]):
            ja = np.zeros((len(ji), 0, jv.shape[1]), np.float32)  # none
        if ja.ndim != 3 or ja.shape[0] != len(ji) or ja.shape[2] != jv.shape[1]:
            raise InputError(f"joint_alternatives must be (len(joint_indices), A, dof); got "
                             f"{ja.shape} for {len(ji)} indices and {jv.shape[1]} joints")
        if len(ji) > 1 and np.any(np.diff(ji) <= 0):
            order = np.argsort(ji, kind="stable")
            ji, jv, ja = ji[order], jv[order], ja[order]
            if np.any(np.diff(ji) == 0):
                raise InputError("joint_indices contains duplicates")
        self.joint_indices = ji
        self.joint_values = np.ascontiguousarray(jv)
        self.joint_alternatives = np.ascontiguousarray(ja)
        self.joint_names = [str(n) for n in self.joint_names]

    # ------------------------------------------------------------------ queries
    @property
    def n_reachable(self) -> int:
        return int(np.count_nonzero(self.reachable))

    def field(self, outside_cap: float = 0.5) -> ReachabilityField:
        """The SDF as a queryable :class:`ReachabilityField` (raises if no SDF is stored)."""
        if self.sdf is None:
            raise InputError("this reachability map has no SDF (run 'reach sdf' / with_sdf)")
        return ReachabilityField(self.spec, self.sdf, outside_cap=outside_cap)

    def joint_solution(self, flat_index: int) -> np.ndarray | None:
        """Stored joint values of a cell (float32 ``(dof,)``), or None if there is none."""
        i = int(flat_index)
        k = int(np.searchsorted(self.joint_indices, i))
        if k < len(self.joint_indices) and self.joint_indices[k] == i:
            return self.joint_values[k].copy()
        return None

    def with_sdf(self, method: str = "edt", ratio: float = 1.0,
                 res_trans: float | None = None, res_rot: float | None = None
                 ) -> ReachabilityMap:
        """A new map with the SDF (re)computed from ``reachable``; ``sdf_info`` is updated."""
        sdf, info = compute_sdf(self.reachable, self.spec, ratio=ratio, method=method,
                                res_trans=res_trans, res_rot=res_rot)
        timings = dict(self.timings)
        timings["sdf_seconds"] = info["seconds"]
        return dataclasses.replace(self, sdf=sdf, sdf_info=info, timings=timings)


# ---------------------------------------------------------------------- file io
def _npy_bytes(a: np.ndarray) -> bytes:
    buf = io.BytesIO()
    np.lib.format.write_array(buf, np.ascontiguousarray(a), allow_pickle=False)
    return buf.getvalue()


def save(rmap: ReachabilityMap, path: str | Path) -> Path:
    """Write ``rmap`` to ``path`` atomically; returns the path."""
    path = Path(path)
    arrays = {"reachable": rmap.reachable, "joint_indices": rmap.joint_indices,
              "joint_values": rmap.joint_values, "joint_alternatives": rmap.joint_alternatives}
    if rmap.sdf is not None:
        arrays["sdf"] = rmap.sdf
    blobs = {name: _npy_bytes(a) for name, a in arrays.items()}
    header = {
        "format": FORMAT_NAME,
        "format_version": FORMAT_VERSION,
        "spec": rmap.spec.to_dict(),
        "robot": rmap.robot,
        "model_hash": rmap.model_hash,
        "joint_names": list(rmap.joint_names),
        "fixtures": jsonable(rmap.fixtures),
        "build": jsonable(rmap.build),
        "timings": jsonable(rmap.timings),
        "sdf_info": jsonable(rmap.sdf_info),
        "arrays": {name: {"member": f"{name}.npy", "dtype": str(arrays[name].dtype),
                          "shape": list(arrays[name].shape),
                          "sha256": hashlib.sha256(b).hexdigest()}
                   for name, b in blobs.items()},
    }
    header[DIGEST_KEY] = header_digest(header)
    with atomic_write(path, "wb", what="reachability file") as fh:
        with zipfile.ZipFile(fh, "w", compression=zipfile.ZIP_DEFLATED, compresslevel=1) as zf:
            zf.writestr(_HEADER, json.dumps(header, indent=1, allow_nan=False))
            for name, b in blobs.items():
                zf.writestr(f"{name}.npy", b, compress_type=_compression(b))
    return path


#: A member is deflated when that leaves at most this fraction of its bytes.
_DEFLATED_AT_MOST = 0.75


def _compression(b: bytes) -> int:
    """Deflate for a member that shrinks by a quarter or more, else stored as it is."""
    return zipfile.ZIP_DEFLATED if len(zlib.compress(b, 1)) <= _DEFLATED_AT_MOST * len(b) \
        else zipfile.ZIP_STORED


def packed_as_written(path: str | Path) -> bool:
    """False for a file written before members were stored uncompressed where deflate
    saves less than a quarter (such a member is still deflated): :func:`save` would lay it
    out differently, and it loads slower. Unreadable files count as laid out (``load``
    reports them)."""
    try:
        with zipfile.ZipFile(path, "r") as zf:
            return not any(i.compress_type == zipfile.ZIP_DEFLATED
                           and i.compress_size > _DEFLATED_AT_MOST * i.file_size
                           for i in zf.infolist())
    except (OSError, zipfile.BadZipFile):
        return True


def read_header(path: str | Path) -> dict:
    """The validated JSON header of a ``.reach`` file (arrays are not read)."""
    path = Path(path)
    with _open(path) as zf:
        return _header(zf, path)


def _open(path: Path) -> zipfile.ZipFile:
    if not path.exists():
        raise FileFormatError(f"reachability file not found: {path}")
    if not path.is_file():
        raise FileFormatError(f"not a file: {path}")
    try:
        return zipfile.ZipFile(path, "r")
    except OSError as exc:
        raise FileFormatError(f"cannot read {path}: {exc.strerror or exc}") from None
    except Exception:  # BadZipFile, and what a damaged directory makes zipfile raise
        raise FileFormatError(f"{path}: not a reachgrasp reachability file "
                              "(not a zip container, or truncated)") from None


def _header(zf: zipfile.ZipFile, path: Path) -> dict:
    try:
        raw = zf.read(_HEADER)
    except KeyError:
        raise FileFormatError(f"{path}: not a reachgrasp reachability file (no {_HEADER})"
                              ) from None
    except Exception as exc:  # BadZipFile, zlib.error, EOFError, NotImplementedError, ...
        raise FileFormatError(f"{path}: corrupt or truncated file ({_one_line(exc)})") from None
    try:
        h = json.loads(raw.decode("utf-8"))
    except (UnicodeDecodeError, ValueError, RecursionError):
        raise FileFormatError(f"{path}: corrupt header ({_HEADER} is not JSON)") from None
    if not isinstance(h, dict) or h.get("format") != FORMAT_NAME:
        fmt = h.get("format") if isinstance(h, dict) else None
        raise FileFormatError(f"{path}: file of another format ({fmt!r}, expected "
                              f"{FORMAT_NAME!r})")
    v = h.get("format_version")
    if v not in _READABLE_VERSIONS:
        raise FileFormatError(f"{path}: unsupported format_version {v!r} (this reachgrasp "
                              f"reads {', '.join(map(str, _READABLE_VERSIONS))})")
    check_digest(h, path)
    for key in ("spec", "arrays"):
        if not isinstance(h.get(key), dict):
            raise FileFormatError(f"{path}: header lacks '{key}'")
    check_metadata(h, path)
    return h


def _one_line(exc: BaseException) -> str:
    text = str(exc).splitlines()
    return text[0] if text and text[0] else type(exc).__name__


def load(path: str | Path, expect_model_hash: str | None = None,
         expect_robot: str | None = None) -> ReachabilityMap:
    """Read and validate a ``.reach`` file (see module docstring)."""
    path = Path(path)
    with _open(path) as zf:
        h = _header(zf, path)
        v = h["format_version"]
        if expect_robot is not None and h.get("robot") != expect_robot:
            raise FileFormatError(f"{path}: built for robot {h.get('robot')!r}, "
                                  f"expected {expect_robot!r}")
        if expect_model_hash is not None and h.get("model_hash") != expect_model_hash:
            raise FileFormatError(f"{path}: built for another robot model (model hash "
                                  f"{str(h.get('model_hash'))[:12]}..., expected "
                                  f"{expect_model_hash[:12]}...)")
        try:
            spec = GridSpec.from_dict(h["spec"])
        except (InputError, TypeError, ValueError, OverflowError) as exc:
            raise FileFormatError(f"{path}: bad grid spec in header: {exc}") from None
        arrays = {}
        for name in ("reachable", "joint_indices", "joint_values", "joint_alternatives", "sdf"):
            meta = h["arrays"].get(name)
            if meta is None:
                if name == "sdf" or (name == "joint_alternatives" and v == 1):
                    continue
                raise FileFormatError(f"{path}: missing array '{name}'")
            arrays[name] = _read_array(zf, path, name, meta)
    shape = spec.shape
    for name in ("reachable", "sdf"):
        if name in arrays and arrays[name].shape != shape:
            raise FileFormatError(f"{path}: array '{name}' has shape {arrays[name].shape}, "
                                  f"grid is {shape}")
    check_arrays(path, arrays["reachable"], arrays["joint_indices"], arrays["joint_values"],
                 arrays.get("sdf"))
    try:
        return ReachabilityMap(
            spec=spec, reachable=arrays["reachable"], sdf=arrays.get("sdf"),
            sdf_info=h.get("sdf_info") or {}, joint_indices=arrays["joint_indices"],
            joint_values=arrays["joint_values"], joint_names=h.get("joint_names") or [],
            joint_alternatives=arrays.get("joint_alternatives", np.zeros((0, 0, 0), np.float32)),
            robot=str(h.get("robot", "")), model_hash=str(h.get("model_hash", "")),
            fixtures=h.get("fixtures") or [], build=h.get("build") or {},
            timings=h.get("timings") or {})
    except InputError as exc:
        raise FileFormatError(f"{path}: inconsistent contents: {exc}") from None


def _read_array(zf: zipfile.ZipFile, path: Path, name: str, meta: dict) -> np.ndarray:
    member = meta.get("member") if isinstance(meta, dict) else None
    if not isinstance(member, str):
        raise FileFormatError(f"{path}: header entry for array '{name}' is malformed")
    try:
        raw = zf.read(member)
    except KeyError:
        raise FileFormatError(f"{path}: missing member {member}") from None
    except Exception as exc:  # BadZipFile, zlib.error, EOFError, NotImplementedError, ...
        raise FileFormatError(f"{path}: corrupt or truncated member {member} "
                              f"({_one_line(exc)})") from None
    if hashlib.sha256(raw).hexdigest() != meta.get("sha256"):
        raise FileFormatError(f"{path}: checksum mismatch in member {member}")
    try:
        a = np.lib.format.read_array(io.BytesIO(raw), allow_pickle=False)
    except Exception as exc:
        raise FileFormatError(f"{path}: member {member} is not a valid .npy array "
                              f"({_one_line(exc)})") from None
    if str(a.dtype) != _DTYPES[name] or list(a.shape) != list(meta.get("shape", [])):
        raise FileFormatError(f"{path}: array '{name}' is {a.dtype}{list(a.shape)}, header "
                              f"says {meta.get('dtype')}{meta.get('shape')}")
    return a

