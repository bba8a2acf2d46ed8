"""Reading and writing single image files, with errors that name the file.

A camera frame is 8-bit colour.  :func:`read_image` refuses, in one line naming the file, what
is not: a file that is not an image, a PNG or JPEG cut short (checked here, before the decoder,
so that libpng and libjpeg print nothing of their own), a grey-scale (one-channel) image, or
pixels of another depth.  Whether anything can be *seen* in a frame is the camera's question
(robot/camera.py :func:`frame_problem`).
"""
from __future__ import annotations

import struct
import zlib
from pathlib import Path

import cv2
import numpy as np

from robot.errors import BadInputError

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
JPEG_START, JPEG_END = b"\xff\xd8", b"\xff\xd9"


def png_problem(data: bytes) -> str | None:
    """Why ``data`` (a file starting with the PNG signature) is not a whole PNG, else None:
    every chunk's length, type and CRC checked, up to IEND."""
    at = len(PNG_SIGNATURE)
    while True:
        if at + 8 > len(data):
            return "truncated PNG (it ends before its IEND chunk)"
        length, kind = struct.unpack(">I4s", data[at:at + 8])
        end = at + 8 + length + 4
        if end > len(data):
            return f"truncated PNG (its {kind.decode('latin-1')!r} chunk is cut short)"
        crc = struct.unpack(">I", data[end - 4:end])[0]
        if zlib.crc32(data[at + 4:end - 4]) != crc:
            return f"corrupt PNG (bad CRC in its {kind.decode('latin-1')!r} chunk)"
        if kind == b"IEND":
            return None
        at = end


def jpeg_problem(data: bytes) -> str | None:
    """Why ``data`` (a file starting with the JPEG start marker) is not a whole JPEG, else None:
    it must end with the end-of-image marker (trailing zero padding allowed)."""
    return None if data.rstrip(b"\x00").endswith(JPEG_END) else "truncated JPEG (no end-of-image marker)"


def read_image(path: str | Path) -> np.ndarray:
    """An image file as an (H, W, 3) uint8 BGR array; BadInputError naming the file if it is not one."""
    path = Path(path)
    if not path.is_file():
        raise BadInputError(f"{path}: image file not found")
    try:
        data = path.read_bytes()
    except OSError as err:
        raise BadInputError(f"{path}: cannot read the image ({err.strerror or err})") from err
    return decode_image(data, str(path))


def decode_image(data: bytes, where: str) -> np.ndarray:
    """Encoded image bytes (a file's, a recorded frame's) as an (H, W, 3) uint8 BGR array;
    BadInputError naming ``where`` if they are not an 8-bit colour image."""
    problem = (png_problem(data) if data.startswith(PNG_SIGNATURE) else
               jpeg_problem(data) if data.startswith(JPEG_START) else None)
    if problem:
        raise BadInputError(f"{where}: {problem}")
    try:
        img = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_UNCHANGED) if data else None
    except cv2.error as err:
        raise BadInputError(f"{where}: not a readable image (PNG, JPEG, BMP, ...)") from err
    if img is None:
        raise BadInputError(f"{where}: not a readable image (PNG, JPEG, BMP, ...)")
    if img.dtype != np.uint8:
        raise BadInputError(f"{where}: {img.dtype} pixels; a camera frame has 8 bits per channel")
    if img.ndim == 2 or img.shape[2] == 1:
        raise BadInputError(f"{where}: a grey-scale image (one channel); a camera frame is colour")
    if img.shape[2] == 4:
        img = cv2.cvtColor(img, cv2.COLOR_BGRA2BGR)
    return img


def write_image(path: str | Path, img: np.ndarray) -> Path:
    """Write an image (format from the extension); BadInputError naming the path on failure."""
    path = Path(path)
    try:
        if path.parent != Path(""):
            path.parent.mkdir(parents=True, exist_ok=True)
        ok = cv2.imwrite(str(path), img)
    except (OSError, cv2.error):
        ok = False
    if not ok:
        raise BadInputError(f"{path}: cannot write the image (is the extension .png and the folder writable?)")
    return path
