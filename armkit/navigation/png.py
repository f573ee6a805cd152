"""A PNG file's declared size and completeness, read without decoding its pixels.

A floor plan is read as an image (:meth:`armkit.navigation.OccupancyGrid.from_file`). Two
hostile cases must be caught before a decoder sees the file: a small file whose header
declares a huge image (a 103-byte PNG of 40,000 x 40,000 pixels expands to gigabytes), and
an image whose compressed data ends early, which Pillow 13 fills with black rows, that is,
obstacles. :func:`check_png` reads the header's size (the IHDR chunk, PNG specification
§11.2.2), then inflates the IDAT stream chunk by chunk, counting its bytes without keeping
them, and compares the count with the size of the filtered rows the header implies (§7.2,
with Adam7's seven passes for interlaced images, §8.2).
"""

from __future__ import annotations

import math
import struct
import zlib
from pathlib import Path

from ..errors import InvalidInput

_SIGNATURE = b"\x89PNG\r\n\x1a\n"
_CHANNELS = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}  # colour type -> samples per pixel
_ADAM7 = ((0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4), (0, 2, 2, 4), (1, 0, 2, 2),
          (0, 1, 1, 2))  # fmt: skip
_PIECE = 1 << 16


def _raw_size(w: int, h: int, bits_per_pixel: int, interlaced: bool) -> int:
    """Bytes of the filtered rows (one filter byte per row) of a w x h image."""

    def rows(pw: int, ph: int) -> int:
        return 0 if pw == 0 or ph == 0 else ph * (1 + math.ceil(pw * bits_per_pixel / 8))

    if not interlaced:
        return rows(w, h)
    return sum(
        rows(math.ceil(max(w - x0, 0) / dx), math.ceil(max(h - y0, 0) / dy))
        for x0, y0, dx, dy in _ADAM7
    )


def check_png(path: Path, max_pixels: int) -> tuple[int, int]:
    """(width, height) of the PNG at ``path``, once its data is known to be complete.

    Raises:
        InvalidInput: Not a PNG, more than ``max_pixels`` pixels, or data that ends before
            the rows the header declares (a truncated or damaged file).
    """
    name = str(path)
    with open(path, "rb") as f:
        if f.read(8) != _SIGNATURE:
            raise InvalidInput(f"{name!r} is not a PNG image (no PNG signature)")
        head = f.read(8 + 13)
        if len(head) < 21 or head[4:8] != b"IHDR":
            raise InvalidInput(f"{name!r} is a damaged PNG: it has no IHDR header")
        w, h, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", head[8:])
        if w * h > max_pixels:
            raise InvalidInput(
                f"{name!r} declares a {w} x {h} image: {w * h:,} pixels, more than the "
                f"{max_pixels:,} a map is read with (MAX_IMAGE_PIXELS)"
            )
        if colour not in _CHANNELS or depth not in (1, 2, 4, 8, 16) or w == 0 or h == 0:
            raise InvalidInput(f"{name!r} is a damaged PNG: its header is not valid")
        expected = _raw_size(w, h, _CHANNELS[colour] * depth, interlace == 1)
        f.read(4)  # the header's CRC (Pillow checks the CRCs)
        inflate, got, ended = zlib.decompressobj(), 0, False
        try:
            while not ended:
                chunk = f.read(8)
                if len(chunk) < 8:
                    break
                length, kind = struct.unpack(">I4s", chunk)
                ended = kind == b"IEND"
                left = length
                while left > 0:
                    piece = f.read(min(left, _PIECE))
                    if not piece:
                        break
                    left -= len(piece)
                    if kind == b"IDAT":
                        got += len(inflate.decompress(piece, expected + 1 - got))
                        while inflate.unconsumed_tail and got <= expected:
                            got += len(inflate.decompress(inflate.unconsumed_tail, expected + 1))
                f.read(4)
        except zlib.error as e:
            raise InvalidInput(f"{name!r} is a damaged PNG: its image data is corrupt ({e})") from e
    if got < expected or not ended:
        raise InvalidInput(
            f"{name!r} is a truncated PNG: its data holds {got:,} of the {expected:,} bytes "
            "its header declares (missing rows are not read as obstacles)"
        )
    return w, h
