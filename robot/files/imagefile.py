"""Reading and writing single image files, with errors that name the file."""
from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from robot.errors import BadInputError


def read_image(path: str | Path) -> np.ndarray:
    """An image file as an (H, W, 3) uint8 BGR array; BadInputError naming the file if unreadable."""
    path = Path(path)
    if not path.is_file():
        raise BadInputError(f"{path}: image file not found")
    try:
        data = np.fromfile(str(path), np.uint8)
        img = cv2.imdecode(data, cv2.IMREAD_COLOR) if data.size else None
    except (OSError, cv2.error):
        img = None
    if img is None:
        raise BadInputError(f"{path}: not a readable image (PNG, JPEG, BMP, ...)")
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
