"""robot/files/imagefile.py: an 8-bit colour image or one line naming the file, and nothing printed
by the decoders of a file cut short."""
import cv2
import numpy as np
import pytest

from robot.errors import BadInputError
from robot.files.imagefile import read_image

FRAME = np.random.default_rng(0).integers(0, 256, (60, 80, 3), dtype=np.uint8)


def encoded(ext, img=FRAME, params=()):
    ok, buf = cv2.imencode(ext, img, list(params))
    assert ok
    return buf.tobytes()


def test_png_jpeg_and_bgra_read_as_bgr(tmp_path):
    (tmp_path / "a.png").write_bytes(encoded(".png"))
    assert np.array_equal(read_image(tmp_path / "a.png"), FRAME)
    (tmp_path / "b.jpg").write_bytes(encoded(".jpg"))
    assert read_image(tmp_path / "b.jpg").shape == FRAME.shape
    bgra = np.dstack([FRAME, np.full(FRAME.shape[:2], 200, np.uint8)])
    (tmp_path / "c.png").write_bytes(encoded(".png", bgra))
    assert np.array_equal(read_image(tmp_path / "c.png"), FRAME)       # the alpha channel dropped


@pytest.mark.parametrize("name, make, needle", [
    ("cut.png", lambda: encoded(".png")[:-4], "truncated PNG (its 'IEND' chunk is cut short)"),
    ("short.png", lambda: encoded(".png")[:30], "truncated PNG (its 'IHDR' chunk is cut short)"),
    ("tail.png", lambda: encoded(".png")[:-12], "truncated PNG (it ends before its IEND chunk)"),
    ("crc.png", lambda: (lambda b: b[:50] + bytes([b[50] ^ 0xFF]) + b[51:])(encoded(".png")),
     "corrupt PNG (bad CRC in its 'IDAT' chunk)"),
    ("cut.jpg", lambda: encoded(".jpg")[:-200], "truncated JPEG (no end-of-image marker)"),
    ("grey.png", lambda: encoded(".png", FRAME[..., 0]), "a grey-scale image (one channel)"),
    ("deep.png", lambda: encoded(".png", FRAME.astype(np.uint16) * 257), "uint16 pixels"),
    ("text.png", lambda: b"not an image", "not a readable image"),
    ("empty.png", lambda: b"", "not a readable image"),
])
def test_what_is_not_an_8_bit_colour_image_is_one_line_naming_the_file(tmp_path, capfd, name, make, needle):
    p = tmp_path / name
    p.write_bytes(make())
    with pytest.raises(BadInputError) as err:
        read_image(p)
    assert str(err.value).startswith(f"{p}: {needle}") and "\n" not in str(err.value)
    assert capfd.readouterr().err == ""                  # libpng / libjpeg said nothing of their own


def test_a_missing_file_is_named(tmp_path):
    with pytest.raises(BadInputError, match="nope.png: image file not found"):
        read_image(tmp_path / "nope.png")
