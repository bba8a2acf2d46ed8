"""robot/files/npzfile.py: one .npz reader, never unpickling, naming the file in every failure."""
import pickle

import numpy as np
import pytest

from robot.errors import BadInputError
from robot.files.npzfile import read_npz


class MyError(BadInputError):
    pass


def read(p, **kw):
    return read_npz(p, ("a", "b"), "thing file", "a thing file", MyError, **kw)


def test_required_and_optional_arrays(tmp_path):
    p = tmp_path / "t.npz"
    np.savez(p, a=np.arange(3), b=np.ones((2, 2)), c=np.int32(7))
    got = read(p)
    assert sorted(got) == ["a", "b"] and got["a"].tolist() == [0, 1, 2]
    got = read(p, optional=("c", "d"))          # d absent: left out, not an error
    assert sorted(got) == ["a", "b", "c"] and int(got["c"]) == 7
    np.savez(p, a=np.arange(3))
    with pytest.raises(MyError, match=r"t\.npz: b: missing array \(not a thing file\?\)"):
        read(p)


@pytest.mark.parametrize("content, needle", [
    (pickle.dumps({"a": 1}), "not an .npz archive (a pickle, which is never loaded)"),
    (b"\x93NUMPY" + b"\x00" * 40, "not an .npz archive (a single .npy array)"),
    (b"PK\x03\x04" + b"\x00" * 100, "corrupt or truncated thing file"),
], ids=["pickle", "npy", "broken-zip"])
def test_bad_files_are_named_in_one_line(tmp_path, content, needle):
    p = tmp_path / "t.npz"
    p.write_bytes(content)
    with pytest.raises(MyError) as err:
        read(p)
    assert str(err.value).startswith(f"{p}: ") and needle in str(err.value) and "\n" not in str(err.value)
    if content.startswith(b"PK"):                 # the reader's own error is kept as the cause, for the log
        assert err.value.__cause__ is not None and not isinstance(err.value.__cause__, BadInputError)


def test_an_object_array_is_refused_not_unpickled(tmp_path):
    p = tmp_path / "t.npz"
    np.savez(p, a=np.array([{"x": 1}], dtype=object), b=np.ones(2))
    with pytest.raises(MyError, match=r"t\.npz: holds a pickled \(object\) array; thing files are plain arrays"):
        read(p)
    with pytest.raises(MyError, match=r"absent\.npz: thing file not found"):
        read(tmp_path / "absent.npz")
