"""The dependency rule of docs/design.md, checked on the source: pta imports nothing from robot or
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


# tests/<folder>/ -> the source folder its tests belong to (tests/README.md)
TEST_FOLDERS = {"p2os": "robot/p2os", "sim": "robot/sim", "sim/urlhandler": "robot/sim/urlhandler",
                "commands": "robot/commands", "collect": "robot/collect", "robot": "robot", "pta": "pta",
                "tools": "tools", "supervisor": "robot/supervisor", "liveview": "robot/liveview",
                "files": "robot/files", "modelfiles": "robot/modelfiles", "datasets": "robot/datasets"}
WHOLE_PACKAGE = {"tools/test_layout.py"}          # tests of a package as a whole, not of one module
ALIASES = {"cli": "__main__"}                     # robot/__main__.py is the command line


def _source_folder(rel: Path) -> str | None:
    folder = rel.parent.as_posix()
    if folder in TEST_FOLDERS:
        return TEST_FOLDERS[folder]
    top, _, rest = folder.partition("/")
    return f"{TEST_FOLDERS[top]}/{rest}" if top == "tools" and rest else None


def test_test_files_mirror_the_source():
    """Every tests/<folder>/test_<module>[_<aspect>].py names a module of the folder it mirrors."""
    tests = ROOT / "tests"
    bad = []
    for path in sorted(tests.rglob("test_*.py")):
        rel = path.relative_to(tests)
        if rel.parent == Path(".") or rel.as_posix() in WHOLE_PACKAGE:
            continue
        src = _source_folder(rel)
        if src is None:
            bad.append(f"tests/{rel}: no source folder for tests/{rel.parent}/ (tests/README.md)")
            continue
        words = path.stem[len("test_"):].split("_")
        names = ["_".join(words[:n]) for n in range(len(words), 0, -1)]
        if not any((ROOT / src / f"{ALIASES.get(n, n)}.py").is_file() for n in names):
            bad.append(f"tests/{rel}: no module {src}/{names[0]}.py (nor a shorter prefix)")
        if not (path.parent / "__init__.py").is_file():
            bad.append(f"tests/{rel.parent}/ has no __init__.py")
    assert not bad, "; ".join(bad)


def private_names_used_across_modules(path: Path, root: Path = ROOT) -> list[str]:
    """``from robot.x import _y`` and ``mod._y`` (``mod`` a project module this file imported) in
    ``path``, in line order, each as ``"where: imports|uses name"`` (``where`` relative to ``root``)."""
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
    project = ("robot", "pta", "tools")
    modules, out = set(), []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module \
                and node.module.split(".")[0] in project:
            for a in node.names:
                if a.name.startswith("_") and not a.name.startswith("__"):
                    out.append((node.lineno, f"{path.relative_to(root)}:{node.lineno} imports {node.module}.{a.name}"))
                else:
                    modules.add(a.asname or a.name)     # may be a module (from robot.sim import transports)
        elif isinstance(node, ast.Import):
            modules |= {a.asname or a.name.split(".")[0] for a in node.names if a.name.split(".")[0] in project}
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id in modules \
                and node.attr.startswith("_") and not node.attr.startswith("__"):
            out.append((node.lineno, f"{path.relative_to(root)}:{node.lineno} uses {node.value.id}.{node.attr}"))
    return [text for _, text in sorted(out)]


def test_no_private_name_crosses_a_module():
    """A name with a leading underscore is its module's own: another module that needs it gets a
    public one (robot/modelfiles/fields.py, robot/datasets/folder.py hold what several share)."""
    bad = [hit for top in ("robot", "pta", "tools") for p in sorted((ROOT / top).rglob("*.py"))
           for hit in private_names_used_across_modules(p)]
    assert bad == []


def test_the_private_name_check_sees_both_forms(tmp_path):
    p = tmp_path / "probe.py"
    p.write_text("from robot.datasets.fm import _entry\nfrom robot.sim import transports\n"
                 "transports._secret()\nimport pta.simulate\npta._x\nimport os\nos._exit(0)\n")
    assert private_names_used_across_modules(p, tmp_path) == [
        "probe.py:1 imports robot.datasets.fm._entry", "probe.py:3 uses transports._secret", "probe.py:5 uses pta._x"]
