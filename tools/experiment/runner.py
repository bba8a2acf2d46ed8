"""Running the experiment: the config with the criterion overrides, the backend, provenance.

:func:`run_experiment` is what ``python -m tools.experiment`` calls and what the tests call:
the same grid on joblib's default backend (processes on this machine) or, with
``backend="dask"``, on the Dask cluster at ``scheduler`` through joblib's Dask backend
(``joblib.parallel_config(backend="dask")`` around the same call).
"""
from __future__ import annotations

import contextlib
import dataclasses
import subprocess
from pathlib import Path

import yaml

from pta.simulate_settings import KEYS as SIMULATE_KEYS
from robot.errors import BadInputError
from tools.experiment.grid import arrangement_files, make_tasks, run_grid

ROOT = Path(__file__).resolve().parents[2]
# --criterion keys: simulate.<key>, every key of the criterion and limits table (paper Sect. 3.4 and the extras)
CRITERION_KEYS = SIMULATE_KEYS


def criterion_overrides(items: list[str]) -> tuple[dict, dict[str, str]]:
    """``["min_progress_m=0.3", "max_turns=18"]`` -> ({"simulate": {...}}, names for messages)."""
    over, names = {}, {}
    for item in items:
        key, sep, text = item.partition("=")
        key = key.strip()
        if not sep or key not in CRITERION_KEYS:
            raise BadInputError(f"--criterion {item!r}: expected KEY=VALUE with KEY one of {', '.join(CRITERION_KEYS)}")
        try:
            over[key] = yaml.safe_load(text)
        except yaml.YAMLError as err:
            raise BadInputError(f"--criterion {item!r}: {text!r} is not a value") from err
        names[f"simulate.{key}"] = f"--criterion {key}"
    return ({"simulate": over} if over else {}), names


@contextlib.contextmanager
def backend(name: str, scheduler: str | None):
    """joblib's default backend, or its Dask backend on the cluster at ``scheduler``."""
    if name != "dask":
        yield
        return
    if not scheduler:
        raise BadInputError("--backend dask needs --scheduler ADDRESS (e.g. tcp://127.0.0.1:8786)")
    try:
        import joblib
        from distributed import Client
    except ImportError as err:
        raise BadInputError(f"--backend dask: {err.name} is not installed (pip install -e '.[dask]')") from err
    try:
        client = Client(scheduler, timeout=10)
    except (OSError, TimeoutError, ValueError) as err:
        raise BadInputError(f"--scheduler {scheduler}: no Dask scheduler there ({type(err).__name__}: {err})") from err
    try:
        with joblib.parallel_config(backend="dask"):
            yield
    finally:
        client.close()


def run_experiment(cfg, arrangements: str | Path, repetitions: int, conditions, jobs: int = -1,
                   backend_name: str = "loky", scheduler: str | None = None, progress: bool = True,
                   im=None) -> list[dict]:
    """The records of every run (grid.RECORD_FIELDS), in arrangement, repetition, condition order."""
    from robot.simulation import simulation_from_config

    sim = simulation_from_config(cfg, conditions[0], im=im, need_im=True)
    tasks = make_tasks(arrangement_files(arrangements), repetitions, conditions)
    with backend(backend_name, scheduler):
        return run_grid(tasks, cfg, sim, n_jobs=jobs, progress=progress)


def git_commit() -> str:
    """The commit of the project tree (with '+ uncommitted changes' when dirty), or 'unknown'."""
    try:
        head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True,
                              timeout=10, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=ROOT,
                               capture_output=True, text=True, timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return head + (" + uncommitted changes" if dirty else "")


def provenance(command: str, cfg, n_runs: int, seconds: float) -> str:
    """The header of every results file: command, commit, models, criterion, size, time."""
    from robot.modelfiles.fm import tactile_w_from_config

    crit = {k: getattr(cfg.simulate, k) for k in CRITERION_KEYS}
    return "\n".join([
        f"Command: `{command}`  ",
        f"Commit: {git_commit()}  ",
        f"Models: FM {cfg.forward.model}, IM {cfg.im.model}, correction {cfg.correction.model}, tactile threshold "
        f"{tactile_w_from_config(cfg):g} px  ",
        f"Criterion and limits (simulate): {', '.join(f'{k}={v}' for k, v in crit.items())}  ",
        f"Runs: {n_runs} in {seconds:.1f} s (seed {cfg.simulate.seed}; frames: one rendered frame per arrangement"
        f"{' and repetition' if cfg.simulate.frames == 'per_repetition' else ' for all repetitions'}, "
        f"shared by all conditions)",
    ])


def replace_simulate(cfg, **changes):
    """cfg with some ``simulate`` fields replaced (already validated values)."""
    return dataclasses.replace(cfg, simulate=dataclasses.replace(cfg.simulate, **changes))
