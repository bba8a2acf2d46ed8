"""The exception tree of pta-robot.

Two families, because the command line treats them differently (docs/design.md):

* :class:`BadInputError` -- something the user handed us is wrong (a config key, a YAML
  file, a model file, an image).  Exit code 2, one line naming the file, key and value.
* :class:`RobotError` -- something went wrong at run time on the link to the robot.
  Exit code 1.  Each message says what to check.
"""
from __future__ import annotations


class PtaError(Exception):
    """Base of every error pta-robot raises on purpose."""


class BadInputError(PtaError):
    """Bad user input: a config value, a data file, a model file, an image (exit 2)."""

    exit_code = 2


class ConfigError(BadInputError):
    """A config file that cannot be used: unknown key, wrong type, value out of range."""


class RobotError(PtaError):
    """A run-time failure on the robot link (exit 1)."""

    exit_code = 1


class RobotConnectionError(RobotError):
    """The robot could not be reached, or the link was lost."""


class ProtocolError(RobotError):
    """The robot answered, but not as P2OS says it should."""


class RobotTimeoutError(RobotError):
    """A motion or a reply did not complete in time (the robot has been stopped)."""


class RobotMotionError(RobotError):
    """The robot refused or broke off a motion: a stalled wheel (collision), the e-stop, motors off."""


class CameraError(RobotError):
    """A frame source stopped delivering frames or cannot be opened."""


def cause_chain(err: BaseException) -> str:
    """The errors beneath ``err`` (``raise ... from cause``), innermost last, as one line:
    ``"; caused by OSError: [Errno 5] Input/output error"``; "" when it wraps nothing."""
    parts, seen, cause = [], {id(err)}, err.__cause__
    while cause is not None and id(cause) not in seen:
        seen.add(id(cause))
        parts.append(f"{type(cause).__name__}: {cause}".splitlines()[0] if str(cause) else type(cause).__name__)
        cause = cause.__cause__
    return "".join(f"; caused by {p}" for p in parts)


def report_error(prog: str, err: PtaError) -> int:
    """One line on stderr for an error that ends a command, and its exit code: ``prog: message``
    for bad input (2), ``prog: ErrorType: message`` for any other pta-robot error (1).  The
    errors it wraps go to the log (logger ``robot``, DEBUG) with their tracebacks."""
    import logging
    import sys

    if err.__cause__ is not None:
        logging.getLogger("robot").debug("%s: %s%s", prog, err, cause_chain(err), exc_info=err)
    if isinstance(err, BadInputError):
        print(f"{prog}: {err}", file=sys.stderr)
        return 2
    print(f"{prog}: {type(err).__name__}: {err}", file=sys.stderr)
    return 1
