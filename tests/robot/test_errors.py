"""robot/errors.py: one line for the user, the wrapped causes kept for the log."""
import ast
import logging
from pathlib import Path

from robot.errors import BadInputError, RobotConnectionError, cause_chain, report_error

ROOT = Path(__file__).resolve().parents[2]


def _wrapped() -> BadInputError:
    """A BadInputError raised from a ValueError raised from an OSError, as caught."""
    try:
        try:
            try:
                raise OSError(5, "Input/output error")
            except OSError as err:
                raise ValueError("bad field") from err
        except ValueError as err:
            raise BadInputError("model.yaml: forward.dx: bad field") from err
    except BadInputError as err:
        return err


def test_the_cause_chain_is_one_line_innermost_last():
    err = _wrapped()
    assert cause_chain(err) == "; caused by ValueError: bad field; caused by OSError: [Errno 5] Input/output error"
    assert cause_chain(RobotConnectionError("no SYNC")) == ""


def test_report_error_prints_one_line_and_logs_the_causes(capsys, caplog):
    with caplog.at_level(logging.DEBUG, logger="robot"):
        assert report_error("pta-robot perceive", _wrapped()) == 2
    assert capsys.readouterr().err == "pta-robot perceive: model.yaml: forward.dx: bad field\n"
    rec = [r for r in caplog.records if r.name == "robot"]
    assert len(rec) == 1 and "caused by OSError" in rec[0].getMessage() and rec[0].exc_info is not None


def test_no_error_is_raised_from_none_in_the_project():
    """``raise ... from None`` throws the underlying error away: a service log then shows only
    the last line.  Wrapping errors keep it (``from err``)."""
    found = []
    for top in ("robot", "pta", "tools"):
        for p in sorted((ROOT / top).rglob("*.py")):
            for node in ast.walk(ast.parse(p.read_text())):
                if isinstance(node, ast.Raise) and isinstance(node.cause, ast.Constant) and node.cause.value is None:
                    found.append(f"{p.relative_to(ROOT)}:{node.lineno}")
    assert found == []
