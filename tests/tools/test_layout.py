"""tools/ grouped by purpose: a command line imports helper modules, never another command line;
every ``python -m tools.<name>`` the project mentions exists; no private copy of K = 1571 / 2 pi
in tools (the tools' geometry itself: tests/tools/fm/test_camera.py, perception/test_matching.py)."""
import ast
import importlib.util
import re
import subprocess
import sys
from pathlib import Path

import pytest


ROOT = Path(__file__).resolve().parents[2]
TOOLS = sorted((ROOT / "tools").rglob("*.py"))


def module_name(path: Path) -> str:
    rel = path.relative_to(ROOT).with_suffix("")
    parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
    return ".".join(parts)


def is_command_line(tree: ast.Module) -> bool:
    """A module with an ``if __name__ == "__main__":`` block (or a package's __main__)."""
    for node in tree.body:
        if isinstance(node, ast.If) and isinstance(node.test, ast.Compare) and \
                isinstance(node.test.left, ast.Name) and node.test.left.id == "__name__":
            return True
    return False


def defines_code(tree: ast.Module) -> bool:
    return any(isinstance(n, (ast.FunctionDef, ast.ClassDef, ast.AsyncFunctionDef)) for n in tree.body)


def tools_imports(tree: ast.Module) -> set[str]:
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("tools"):
            out.add(node.module)
            out |= {f"{node.module}.{a.name}" for a in node.names}   # from tools.fm import make_models
        elif isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name.startswith("tools")}
    return out


PARSED = {module_name(p): (p, ast.parse(p.read_text(encoding="utf-8"))) for p in TOOLS}
COMMAND_LINES = {name for name, (p, tree) in PARSED.items() if is_command_line(tree) or p.name == "__main__.py"}


def test_a_command_line_imports_helpers_never_another_command_line():
    assert {"tools.bench.__main__", "tools.fm.make_models", "tools.perception.measure_perception"} <= COMMAND_LINES
    bad = []
    for name, (path, tree) in PARSED.items():
        if not defines_code(tree):
            continue          # a thin entry (tools/make_models.py) only re-exports a main
        for imp in tools_imports(tree) & COMMAND_LINES:
            bad.append(f"{path.relative_to(ROOT)} imports the command line {imp}")
    assert not bad, "; ".join(bad)


def test_thin_entries_are_thin():
    for name, (path, tree) in PARSED.items():
        if name in COMMAND_LINES and not defines_code(tree):
            assert len(path.read_text().splitlines()) <= 12, path


def test_no_function_in_tools_is_over_80_lines():
    long = [f"{p.relative_to(ROOT)}:{n.lineno} {n.name} ({n.end_lineno - n.lineno + 1} lines)"
            for name, (p, tree) in PARSED.items() for n in ast.walk(tree)
            if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef)) and n.end_lineno - n.lineno + 1 > 80]
    assert not long, "; ".join(long)


def _mentioned_tool_modules() -> dict[str, list[str]]:
    """Every ``-m tools.<name>`` in the Makefile, README, docs, tools and tests -> where."""
    files = [ROOT / "Makefile", ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md")), *TOOLS,
             *sorted((ROOT / "tests").rglob("*.py"))]
    found: dict[str, list[str]] = {}
    for f in files:
        for m in re.finditer(r"-m (tools(?:\.\w+)*)(?![\w.<])", f.read_text(encoding="utf-8")):
            found.setdefault(m.group(1), []).append(str(f.relative_to(ROOT)))
    return found


def test_every_mentioned_tool_command_exists_and_runs_as_a_module():
    found = _mentioned_tool_modules()
    # the entries scripts outside the project use (make bench, make models) are among them
    assert {"tools.bench", "tools.make_models", "tools.gen_arrangements", "tools.write_config"} <= set(found)
    missing = []
    for mod, where in found.items():
        spec = importlib.util.find_spec(mod)
        if spec is None:
            missing.append(f"{mod} (in {', '.join(sorted(set(where)))})")
            continue
        runnable = mod + ".__main__" if spec.submodule_search_locations else mod
        if runnable not in COMMAND_LINES:
            missing.append(f"{mod} is not a command line (in {', '.join(sorted(set(where)))})")
    assert not missing, "; ".join(missing)


@pytest.mark.parametrize("argv", [
    ["-m", "tools.make_models", "--help"],
    ["-m", "tools.gen_arrangements", "--help"],
    ["-m", "tools.write_config", "--check"],
    ["-m", "tools.fm.fm_eval", "--help"],
    ["-m", "tools.perception.measure_perception", "--help"],
])
def test_entry_modules_run(argv):
    r = subprocess.run([sys.executable, *argv], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip()


def test_no_private_copy_of_the_panorama_geometry_in_tools():
    # K = 1571 / (2 pi) and the 1571 px width belong to pta.geometry and the config
    for path in TOOLS:
        for i, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            code = line.split("#")[0]
            assert not re.search(r"\b1571\b|PX_PER_RAD|\b250\.03\b", code), f"{path.relative_to(ROOT)}:{i}: {line}"
