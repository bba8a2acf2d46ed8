"""robot/files/yamlfile.py: reading a YAML file with its format named, writing one atomically."""
import numpy as np
import pytest

from robot.errors import BadInputError
import yaml

from robot.files.yamlfile import plain, read_format, read_yaml, write_yaml


class MyError(BadInputError):
    pass


def test_read_format_names_the_file_for_a_non_mapping_or_another_format(tmp_path):
    p = tmp_path / "m.yaml"
    p.write_text("- a\n- b\n", encoding="utf-8")
    with pytest.raises(MyError, match=r"m\.yaml: the top level must be a mapping, got list"):
        read_format(p, "manifest", "x/1", MyError)
    p.write_text("format: x/2\n", encoding="utf-8")
    with pytest.raises(MyError, match=r"m\.yaml: format: 'x/2' is not 'x/1'"):
        read_format(p, "manifest", "x/1", MyError)
    p.write_text("format: x/1\nn: 3\n", encoding="utf-8")
    assert read_format(p, "manifest", "x/1", MyError) == {"format": "x/1", "n": 3}
    with pytest.raises(MyError, match="absent.yaml: manifest not found"):
        read_format(tmp_path / "absent.yaml", "manifest", "x/1", MyError)


def test_write_yaml_comments_the_header_keeps_key_order_and_leaves_no_temporary(tmp_path):
    p = tmp_path / "sub" / "f.yaml"          # the folder does not exist yet
    assert write_yaml(p, {"z": 1, "a": [1.5, 2]}, "first line\nsecond") == p
    assert p.read_text(encoding="utf-8") == "# first line\n# second\nz: 1\na: [1.5, 2]\n"
    assert sorted(q.name for q in p.parent.iterdir()) == ["f.yaml"]


def test_plain_gives_python_values():
    thing = object()
    out = plain({1: (np.int64(2), np.float32(0.5)), "a": np.array([1, 2]), "p": thing})
    assert out == {"1": [2, 0.5], "a": [1, 2], "p": str(thing)}
    assert type(out["1"][0]) is int and type(out["1"][1]) is float and type(out["a"][0]) is int


def test_a_file_that_is_not_yaml_is_one_line_that_keeps_the_parsers_error_as_its_cause(tmp_path):
    p = tmp_path / "bad.yaml"
    p.write_text("a: [1, 2\nb: 3\n")
    with pytest.raises(MyError) as err:
        read_yaml(p, "thing", MyError)
    assert str(err.value).startswith(f"{p}: not valid YAML") and "\n" not in str(err.value)
    assert isinstance(err.value.__cause__, yaml.YAMLError)
    with pytest.raises(MyError) as err:
        read_yaml(tmp_path / "none.yaml", "thing", MyError)
    assert isinstance(err.value.__cause__, FileNotFoundError)
