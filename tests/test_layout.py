"""The dependency rule of DESIGN.md, checked on the source: pta imports nothing from robot or
tools (pure maths, no IO), and robot/sim imports nothing from pta (the world does not know the
robot's mind)."""
import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def imported_packages(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            out.add(node.module.split(".")[0])
    return out


@pytest.mark.parametrize("folder, forbidden", [
    ("pta", {"robot", "tools", "serial", "yaml", "time", "socket", "threading"}),
    ("robot/sim", {"pta", "tools"}),
    ("robot", {"tools"}),
])
def test_dependency_rule(folder, forbidden):
    bad = []
    for path in sorted((ROOT / folder).rglob("*.py")):
        hit = imported_packages(path) & forbidden
        if hit:
            bad.append(f"{path.relative_to(ROOT)} imports {', '.join(sorted(hit))}")
    assert not bad, "; ".join(bad)


def test_nothing_loads_pickle():
    for path in list((ROOT / "robot").rglob("*.py")) + list((ROOT / "pta").rglob("*.py")) + \
            list((ROOT / "tools").rglob("*.py")):
        text = path.read_text(encoding="utf-8")
        assert "allow_pickle=True" not in text.replace(" ", ""), path
        assert "pickle.load" not in text and "yaml.load(" not in text and "unsafe_load" not in text, path


def test_the_p2os_driver_knows_nothing_of_the_simulator():
    """robot/p2os speaks P2OS to any pyserial port; the sim:// scheme is the edge's (robot/connect.py)."""
    bad = []
    for path in sorted((ROOT / "robot" / "p2os").rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
        for node in ast.walk(tree):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else \
                [node.module or ""] if isinstance(node, ast.ImportFrom) else []
            bad += [f"{path.relative_to(ROOT)} imports {n}" for n in names if n == "robot.sim" or
                    n.startswith("robot.sim.") or n == "robot.connect"]
    assert not bad, "; ".join(bad)
