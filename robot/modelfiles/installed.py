"""The installed model set: installing a refitted one (``refit --install``) into models/, keeping the
previous one, rolling back, and the lock under which a reader (the service at start) loads the set.

The set is the files the config names: ``forward.model`` (fm.yaml), ``correction.model``
(correction.yaml), ``im.model`` (im.npz) and its sidecar (im.yaml); they must share one folder
(the models folder).  Installing never hands a reader half a file or half a set:

1. an exclusive ``flock`` on the models folder is taken (:func:`models_lock`); the service takes
   the shared one while it loads its models at start (robot/commands/run.py), so it loads either
   the whole old set or the whole new one, and an install waits for a start in progress;
2. the current files are copied into ``.previous.tmp-*`` beside them with ``manifest.yaml``
   (each file's sha256), fsynced, and that folder renamed to ``previous/`` (the old ``previous/``,
   if any, renamed away first and deleted after);
3. the new files are copied into ``.staging-*`` in the models folder (the same file system),
   fsynced, and each renamed onto its target with os.replace (atomic), the folder fsynced.

A crash between 2 and 3 leaves the current set whole; during 3 a crash may leave part of the new
set, and ``--rollback`` restores the previous one.  Rollback is the same rename of copies of
``previous/``'s files (their sha256 checked against its manifest first), byte for byte, then
``previous/`` is deleted.
"""
from __future__ import annotations

import contextlib
import datetime as _dt
import fcntl
import os
import shutil
import tempfile
from pathlib import Path

from robot.errors import BadInputError

PREVIOUS = "previous"
MANIFEST = "manifest.yaml"


def model_targets(cfg) -> dict[str, Path]:
    """name in a refit folder -> the installed file it replaces; BadInputError when not in one folder."""
    from robot.config import project_path
    from robot.modelfiles.im import sidecar

    im = project_path(cfg.im.model)
    targets = {"fm.yaml": project_path(cfg.forward.model), "correction.yaml": project_path(cfg.correction.model),
               "im.npz": im, "im.yaml": sidecar(im)}
    folders = {p.parent.resolve() for p in targets.values()}
    if len(folders) != 1:
        raise BadInputError(f"forward.model, correction.model and im.model must share one folder to be "
                            f"installed as a set; they are in {', '.join(sorted(map(str, folders)))}")
    return targets


def models_folder(cfg) -> Path:
    return next(iter(model_targets(cfg).values())).parent


@contextlib.contextmanager
def models_lock(folder: str | Path, shared: bool):
    """flock on the models folder itself (works on a read-only tree): shared to load, exclusive to install."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:          # no folder (yet): nothing to be consistent with
        yield
        return
    try:
        fcntl.flock(fd, fcntl.LOCK_SH if shared else fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)         # closing releases the lock


@contextlib.contextmanager
def reading_models(cfg):
    """The shared lock a reader of the whole set holds while it loads it (the service at start,
    robot/commands/run.py): on the folder of ``forward.model``, where an install takes the exclusive one."""
    from robot.config import project_path

    with models_lock(project_path(cfg.forward.model).parent, shared=True):
        yield


def _sha(path: Path) -> str:
    from robot.files.atomic import sha256_file

    return sha256_file(path)


def _copy_synced(src: Path, dst: Path) -> None:
    shutil.copyfile(src, dst)
    with open(dst, "rb+") as fh:
        os.fsync(fh.fileno())


def _fsync_dir(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _replace_all(files: dict[Path, Path], folder: Path, between=None) -> None:
    """Copy each source into a staging folder in ``folder``, then os.replace each onto its target."""
    staging = Path(tempfile.mkdtemp(prefix=".staging-", dir=folder))
    try:
        staged = {}
        for i, (target, src) in enumerate(files.items()):
            staged[target] = staging / f"{i}-{target.name}"
            _copy_synced(src, staged[target])
        _fsync_dir(staging)
        for k, (target, tmp) in enumerate(staged.items()):
            if between is not None:
                between(k)
            os.replace(tmp, target)
        _fsync_dir(folder)
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def install(cfg, new_dir: str | Path, note: dict | None = None, between=None) -> Path:
    """Install the set in ``new_dir`` (fm.yaml, correction.yaml, im.npz, im.yaml) over the configured
    models, the current ones kept in ``previous/``; returns the previous folder.  ``between(k)``: called
    before the k-th file is renamed into place (tests)."""
    from robot.files.yamlfile import write_yaml

    new_dir = Path(new_dir)
    targets = model_targets(cfg)
    missing = [n for n in targets if not (new_dir / n).is_file()]
    if missing:
        raise BadInputError(f"--install: {new_dir}: {', '.join(missing)} missing (not a refit output folder)")
    folder = models_folder(cfg)
    with models_lock(folder, shared=False):
        keep = Path(tempfile.mkdtemp(prefix=".previous.tmp-", dir=folder))
        try:
            manifest = {"format": "pta-models-previous/1",
                        "date": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
                        "replaced_by": dict(note or {}), "files": {}}
            for name, target in targets.items():
                if target.is_file():
                    _copy_synced(target, keep / name)
                    manifest["files"][name] = {"target": target.name, "sha256": _sha(target)}
            write_yaml(keep / MANIFEST, manifest, "The model set refit --install replaced; refit --rollback "
                                                  "restores it byte for byte (robot/modelfiles/installed.py).")
            _fsync_dir(keep)
            prev, old = folder / PREVIOUS, None
            if prev.exists():
                old = folder / f".previous.old-{os.getpid()}"
                os.replace(prev, old)
            os.replace(keep, prev)
            _fsync_dir(folder)
            if old is not None:
                shutil.rmtree(old, ignore_errors=True)
        except BaseException:
            shutil.rmtree(keep, ignore_errors=True)
            raise
        _replace_all({t: new_dir / n for n, t in targets.items()}, folder, between)
    return prev


def rollback(cfg, between=None) -> list[Path]:
    """Bring back the set in ``previous/`` byte for byte; returns the files restored."""
    from robot.files.yamlfile import read_yaml

    targets = model_targets(cfg)
    folder = models_folder(cfg)
    prev = folder / PREVIOUS
    with models_lock(folder, shared=False):
        if not (prev / MANIFEST).is_file():
            raise BadInputError(f"--rollback: {prev}: no previous model set to bring back")
        manifest = read_yaml(prev / MANIFEST, "previous models' manifest")
        files = (manifest or {}).get("files") if isinstance(manifest, dict) else None
        if not isinstance(files, dict) or not files:
            raise BadInputError(f"--rollback: {prev / MANIFEST}: files: no files listed")
        todo = {}
        for name, entry in files.items():
            src = prev / str(name)
            if name not in targets or not src.is_file() or _sha(src) != (entry or {}).get("sha256"):
                raise BadInputError(f"--rollback: {src}: missing or not the file its manifest lists "
                                    f"(sha256 differs); nothing restored")
            todo[targets[name]] = src
        _replace_all(todo, folder, between)
        shutil.rmtree(prev)
        _fsync_dir(folder)
    return list(todo)
