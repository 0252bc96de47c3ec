"""Minimal safetensors reader/writer (Debian 12 ships no python3-safetensors).

Layout: 8-byte little-endian header length, a JSON header {name: {dtype, shape, data_offsets}}
plus optional "__metadata__" (str -> str), then the raw little-endian tensor bytes. The writer is
deterministic - tensors in name order, compact JSON with sorted keys, no padding beyond the
format's 8-byte alignment of the header - so equal inputs give equal bytes.
"""
from __future__ import annotations

import json
import struct
from typing import Dict, Optional, Tuple

import numpy as np

_DTYPES = {"F32": np.float32, "F64": np.float64, "I32": np.int32, "I64": np.int64, "I8": np.int8, "U8": np.uint8}
_NAMES = {np.dtype(v).str: k for k, v in _DTYPES.items()}


def dumps(tensors: Dict[str, np.ndarray], metadata: Optional[Dict[str, str]] = None) -> bytes:
    header = {}
    chunks = []
    offset = 0
    for name in sorted(tensors):
        array = np.ascontiguousarray(tensors[name])
        little = array.astype(array.dtype.newbyteorder("<"), copy=False)
        key = _NAMES.get(little.dtype.str)
        if key is None:
            raise TypeError(f"{name}: unsupported dtype {array.dtype}")
        raw = little.tobytes()
        header[name] = {"dtype": key, "shape": list(array.shape), "data_offsets": [offset, offset + len(raw)]}
        chunks.append(raw)
        offset += len(raw)
    if metadata:
        header["__metadata__"] = {str(k): str(v) for k, v in metadata.items()}
    text = json.dumps(header, sort_keys=True, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 8)
    return struct.pack("<Q", len(text)) + text + b"".join(chunks)


def save(path: str, tensors: Dict[str, np.ndarray], metadata: Optional[Dict[str, str]] = None) -> bytes:
    blob = dumps(tensors, metadata)
    with open(path, "wb") as f:
        f.write(blob)
    return blob


def loads(blob: bytes) -> Tuple[Dict[str, np.ndarray], Dict[str, str]]:
    if len(blob) < 8:
        raise ValueError("truncated safetensors file")
    (n,) = struct.unpack("<Q", blob[:8])
    if 8 + n > len(blob):
        raise ValueError("header length beyond end of file")
    header = json.loads(blob[8:8 + n])
    metadata = header.pop("__metadata__", {})
    data = blob[8 + n:]
    tensors = {}
    for name, info in header.items():
        dtype = np.dtype(_DTYPES[info["dtype"]]).newbyteorder("<")
        begin, end = info["data_offsets"]
        count = int(np.prod(info["shape"])) if info["shape"] else 1
        if not (0 <= begin <= end <= len(data)) or end - begin != count * dtype.itemsize:
            raise ValueError(f"{name}: data offsets do not fit its shape and dtype")
        tensors[name] = np.frombuffer(data[begin:end], dtype=dtype).reshape(info["shape"]).astype(dtype.newbyteorder("="))
    return tensors, metadata


def load(path: str):
    with open(path, "rb") as f:
        return loads(f.read())
