"""The shipped model set as refit installs it: copied to a folder of its own, read back byte for byte."""
import shutil
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
MODEL_FILES = ("fm.yaml", "correction.yaml", "im.npz", "im.yaml")


def copy_models(dest: Path) -> Path:
    """``dest`` (created) holding a copy of every file of the shipped model set."""
    dest.mkdir(parents=True, exist_ok=True)
    for n in MODEL_FILES:
        shutil.copyfile(ROOT / "models" / n, dest / n)
    return dest


def model_bytes(folder: Path) -> dict:
    """{file name: its bytes} of the model set in ``folder``."""
    return {n: (folder / n).read_bytes() for n in MODEL_FILES}
