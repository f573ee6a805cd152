"""MATLAB ``.mat`` maps (format 5, as MATLAB's ``save`` writes them), read with bounds checks.

SciPy's ``loadmat`` says in its own documentation that its reader is not hardened for
untrusted input: of 240 truncated or byte-flipped copies of a small map file, one ended the
process with SIGBUS (scipy 1.17.1; see scipy pull requests 25166 and 25349). A map needs
only the numeric and logical 2-D matrices of a file, so armkit reads those itself, checking
every length against the bytes there are before it is used.

The format (MathWorks, "MAT-File Format", 2023, ch. 1): a 128-byte header whose last two
bytes, ``IM`` or ``MI``, give the byte order; then data elements, each an 8-byte tag (data
type, byte count; or the 4-byte "small element" form, count in the upper half) and its
data, padded to 8 bytes. An ``miCOMPRESSED`` element holds one zlib-compressed element
(inflated here up to a bound). An ``miMATRIX`` holds the array flags (class, and the
logical and complex bits), the dimensions, the name and the real part, stored in any numeric
type and column-major. Other classes (cells, structs, characters, sparse, objects) and the
HDF5-based format 7.3 are not maps: they are left out, or refused with what to do.
"""

from __future__ import annotations

import math
import zlib
from pathlib import Path

import numpy as np

from ..errors import InvalidInput

_MI_MATRIX, _MI_COMPRESSED = 14, 15
_MI_TYPES = {1: "i1", 2: "u1", 3: "i2", 4: "u2", 5: "i4", 6: "u4", 7: "f4", 9: "f8",
             12: "i8", 13: "u8"}  # fmt: skip
_MX_CLASSES = {6: "f8", 7: "f4", 8: "i1", 9: "u1", 10: "i2", 11: "u2", 12: "i4", 13: "u4",
               14: "i8", 15: "u8"}  # fmt: skip
_LOGICAL, _COMPLEX = 0x0200, 0x0800


class _Bad(Exception):
    """The file breaks the format (the message says where)."""


def _tag(buf: bytes, pos: int, order: str) -> tuple[int, int, int]:
    """(data type, byte count, data start) of the element whose tag starts at ``pos``."""
    if pos + 8 > len(buf):
        raise _Bad(f"an element tag at byte {pos} runs past the end (a truncated file)")
    first, second = np.frombuffer(buf, f"{order}u4", 2, pos).tolist()
    if first >> 16:  # the small element form: 4 bytes of data inside the tag
        count = first >> 16
        if count > 4:
            raise _Bad(f"a small element at byte {pos} claims {count} bytes")
        return first & 0xFFFF, count, pos + 4
    if pos + 8 + second > len(buf):
        raise _Bad(f"the element at byte {pos} claims {second} bytes; {len(buf) - pos - 8} remain")
    return first, second, pos + 8


def _numeric(buf: bytes, pos: int, order: str) -> tuple[np.ndarray, int]:
    """A numeric subelement at ``pos``: (its values, the position after it)."""
    mdtype, count, start = _tag(buf, pos, order)
    if mdtype not in _MI_TYPES:
        raise _Bad(f"data type {mdtype} at byte {pos} is not numeric")
    dtype = np.dtype(order + _MI_TYPES[mdtype])
    if count % dtype.itemsize:
        raise _Bad(f"{count} bytes at byte {pos} are not whole {dtype} values")
    values = np.frombuffer(buf, dtype, count // dtype.itemsize, start)
    end = start + count if start == pos + 8 else pos + 8
    return values, end + (-(end - pos) % 8)


def _matrix(buf: bytes, order: str, max_cells: int) -> tuple[str, np.ndarray] | None:
    """The (name, 2-D array) of an miMATRIX element's data ``buf``, or None if not numeric."""
    flags, pos = _numeric(buf, 0, order)
    if len(flags) < 2:
        raise _Bad("the array flags are missing")
    cls, logical, complex_ = int(flags[0]) & 0xFF, int(flags[0]) & _LOGICAL, flags[0] & _COMPLEX
    dims, pos = _numeric(buf, pos, order)
    mdtype, count, start = _tag(buf, pos, order)
    if mdtype not in (1, 2):
        raise _Bad(f"the array name has data type {mdtype}")
    name = bytes(buf[start : start + count]).decode("ascii", "replace")
    end = start + count if start == pos + 8 else pos + 8
    pos = end + (-(end - pos) % 8)
    if cls not in _MX_CLASSES or complex_ or len(dims) != 2:
        return None  # a cell, struct, char, sparse or object, a complex or n-D array
    shape = tuple(int(d) for d in dims)
    if min(shape) < 0:
        raise _Bad(f"variable {name!r} has negative dimensions {shape}")
    if math.prod(shape) > max_cells:
        raise _Bad(
            f"variable {name!r} of shape {shape}: {math.prod(shape):,} cells, more than the "
            f"{max_cells:,} a map is read with (MAX_IMAGE_PIXELS)"
        )
    real, _ = _numeric(buf, pos, order)
    if real.size != math.prod(shape):
        raise _Bad(f"variable {name!r} of shape {shape} holds {real.size} values")
    out = real.astype(bool if logical else _MX_CLASSES[cls]).reshape(shape, order="F")
    return name, out


def _inflate(data: bytes, limit: int) -> bytes:
    """The inflated ``data`` (zlib), at most ``limit`` bytes of it: a bomb stops there."""
    d = zlib.decompressobj()
    out = d.decompress(data, limit + 1)
    if len(out) > limit:
        raise _Bad(f"a compressed element inflates beyond {limit:,} bytes")
    if not d.eof:
        raise _Bad("a compressed element ends early (a truncated file)")
    return out


def mat_arrays(path: Path, max_cells: int) -> dict[str, np.ndarray]:
    """The numeric and logical 2-D variables of the ``.mat`` file at ``path``, by name.

    Raises:
        InvalidInput: The file cannot be read, is not a format-5 MAT file (format 7.3 is
            named, with what to do), breaks the format anywhere (a truncated or damaged
            file), or declares a variable of more than ``max_cells`` cells.
    """
    name = str(path)
    try:
        buf = Path(path).read_bytes()
    except OSError as e:
        raise InvalidInput(f"cannot read the .mat file {name!r}: {e}") from e
    if buf[:19] == b"MATLAB 7.3 MAT-file":
        raise InvalidInput(
            f"{name!r} is a MATLAB 7.3 (HDF5) file; save the map with save(..., '-v7')"
        )
    if len(buf) < 128 or buf[126:128] not in (b"IM", b"MI"):
        raise InvalidInput(f"{name!r} is not a MATLAB format-5 .mat file")
    order = "<" if buf[126:128] == b"IM" else ">"
    arrays: dict[str, np.ndarray] = {}
    limit = 16 * max_cells + 65536  # the largest matrix element a map can need, inflated
    try:
        pos = 128
        while pos < len(buf):
            mdtype, count, start = _tag(buf, pos, order)
            pos = start + count  # top-level elements are not padded (MATLAB and scipy)
            data = buf[start:pos]
            if mdtype == _MI_COMPRESSED:  # one element, compressed
                inner = _inflate(data, limit)
                mdtype, count, start = _tag(inner, 0, order)
                data = inner[start : start + count]
            if mdtype == _MI_MATRIX:
                found = _matrix(data, order, max_cells)
                if found is not None:
                    arrays[found[0]] = found[1]
    except _Bad as e:
        raise InvalidInput(f"{name!r} is a damaged .mat file: {e}") from None
    return arrays
