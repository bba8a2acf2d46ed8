"""The documentation cites only what the project carries, and the README stays a user's guide.

Citations: every ``*.md`` name in a comment or string (docstrings included) of any ``.py`` file
and anywhere in any ``.md`` file of the project must name a file of the project:

* a name with a ``/`` is a path and must exist, inside the project, relative to the project
  root or to the citing file's folder (``docs/design.md``, ``tests/README.md``);
* a bare name (``README.md``) must be the name of some file in the project;
* an absolute path never counts: the project must stand alone.
  URLs (``scheme://...``) are not citations of project files and are skipped.

Sections: a citation ``docs/p2os.md sect. N`` (or ``sect. N-M``, ``sections N, M``) needs a
heading ``## N.`` in docs/p2os.md, ``docs/simulated-world.md Sect. N`` a heading ``## N `` there,
and ``docs/design.md`` followed by a comma and a capitalised word (or that word in double
quotes) a heading of that name in docs/design.md.
"""
import io
import re
import tokenize
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SKIP_DIRS = {".git", ".venv", "venv", "__pycache__", ".pytest_cache", ".hypothesis", "runs", "out", "build"}

MD_NAME = re.compile(r"(?<![\w.\-/])(/?(?:\.{1,2}/)*(?:[\w.\-]+/)*[\w\-][\w.\-]*\.md)(?![\w/])")
URL = re.compile(r"\b[a-z][a-z0-9+.\-]*://\S+", re.I)


def project_files(root: Path) -> list[Path]:
    out = []
    for p in root.rglob("*"):
        rel = p.relative_to(root)
        if any(part in SKIP_DIRS or part.endswith(".egg-info") for part in rel.parts[:-1]):
            continue
        if p.is_file():
            out.append(p)
    return out


def python_text(path: Path) -> str:
    """The comments and string literals (docstrings included) of a Python file."""
    src = path.read_text(encoding="utf-8")
    parts = []
    for tok in tokenize.generate_tokens(io.StringIO(src).readline):
        if tok.type in (tokenize.COMMENT, tokenize.STRING) or tok.type == getattr(tokenize, "FSTRING_MIDDLE", -1):
            parts.append(tok.string)
    return "\n".join(parts)


def cited_text(path: Path) -> str:
    return python_text(path) if path.suffix == ".py" else path.read_text(encoding="utf-8")


def md_citations(text: str) -> list[str]:
    return MD_NAME.findall(URL.sub(" ", text))


def unresolved(name: str, citing: Path, root: Path, basenames: set[str]) -> bool:
    """True when ``name``, cited in ``citing``, names no file of the project at ``root``."""
    if name.startswith("/"):
        return True
    if "/" not in name:
        return name not in basenames
    for base in (root, citing.parent):
        target = (base / name).resolve()
        if target.is_file() and target.is_relative_to(root.resolve()):
            return False
    return True


def broken_citations(root: Path) -> list[str]:
    files = project_files(root)
    basenames = {p.name for p in files}
    bad = []
    for path in files:
        if path.suffix not in (".py", ".md"):
            continue
        for name in md_citations(cited_text(path)):
            if unresolved(name, path, root, basenames):
                bad.append(f"{path.relative_to(root)}: cites {name}, which is not in the project")
    return bad


def test_every_md_citation_names_a_file_of_the_project():
    bad = broken_citations(ROOT)
    assert not bad, "\n".join(bad)


def _copy(tmp_path: Path, files: dict[str, str]) -> Path:
    """Write ``files`` under ``tmp_path``; ``@md`` in a text stands for the suffix, so that this
    file's own examples of bad citations are not citations themselves."""
    for rel, text in files.items():
        rel = rel.replace("@md", ".md")
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_text(text.replace("@md", ".md"), encoding="utf-8")
    return tmp_path


def test_the_rule_on_a_small_tree(tmp_path):
    """The checker itself, on a tree built here: each kind of bad citation is caught, each good one passes."""
    root = _copy(tmp_path, {
        "docs/design@md": "See `docs/p2os@md` and p2os@md; the tests: tests/README@md.\n",
        "docs/p2os@md": "Back to design@md (a bare name) and to ./design@md (beside it).\n",
        "tests/README@md": "x\n",
        "pkg/mod.py": '"""Format (docs/design@md "Files")."""\nX = 1  # see docs/p2os@md\n'
                      'URL = "file:///opt/pta-robot/README@md"  # a URL is not a citation\n',
    })
    assert broken_citations(root) == []
    cases = {
        "pkg/a.py": '"""As DESIGN@md says."""\n',                          # a bare name nobody carries
        "pkg/b.py": "X = 1  # docs/missing@md\n",                         # a path that does not exist
        "pkg/c.py": '"""The team\'s ../shared/reference/sim-camera@md."""\n',  # outside the project
        "docs/d@md": "From /work/shared/DESIGN@md.\n",                    # an absolute path
        "docs/e@md": "See [the protocol](p2os-protocol@md).\n",           # a link to a missing file
    }
    for rel, text in cases.items():
        _copy(root, {rel: text})
        bad = broken_citations(root)
        path = rel.replace("@md", ".md")
        assert len(bad) == 1 and bad[0].startswith(path), (rel, bad)
        (root / path).unlink()
    # a name in code, not in a comment or a string, is no citation
    _copy(root, {"pkg/f.py": "import os\nx = os.path\n"})
    assert broken_citations(root) == []


# --------------------------------------------------------------------------- cited sections
def _headings(doc: str, pattern: str) -> set[str]:
    return set(re.findall(pattern, (ROOT / doc).read_text(encoding="utf-8"), re.M))


def _numbers(spec: str) -> list[int]:
    out = []
    for a, b in re.findall(r"(\d+)(?:\s*-\s*(\d+))?", spec):
        out += list(range(int(a), int(b or a) + 1))
    return out


def section_citations() -> list[tuple[str, str, str]]:
    """(citing file, doc, section) of every numbered or named section citation."""
    out = []
    files = [p for p in project_files(ROOT) if p.suffix in (".py", ".md")]
    for path in files:
        text = cited_text(path)
        rel = str(path.relative_to(ROOT))
        for m in re.finditer(r"docs/p2os\.md[,`]?\s*\(?(?:sect\.|sections?)\s+([\d\s,\-]*\d(?:\s+and\s+\d+)?)", text):
            out += [(rel, "docs/p2os.md", str(n)) for n in _numbers(m.group(1))]
        for m in re.finditer(r"docs/simulated-world\.md`?,?\s*\(?Sects?\.\s+([\d\s,\-]*\d)", text):
            out += [(rel, "docs/simulated-world.md", str(n)) for n in _numbers(m.group(1))]
        for m in re.finditer(r'docs/design\.md(?:, ([A-Z]\w+)| "([A-Z]\w+)")', text):
            out.append((rel, "docs/design.md", m.group(1) or m.group(2)))
    return out


def test_cited_sections_exist():
    p2os = _headings("docs/p2os.md", r"^## (\d+)\.")
    world = _headings("docs/simulated-world.md", r"^## (\d+) ")
    design = _headings("docs/design.md", r"^#{2,3} (\w+)")
    have = {"docs/p2os.md": p2os, "docs/simulated-world.md": world, "docs/design.md": design}
    cites = section_citations()
    assert len(cites) >= 20, "the section citations were not found (pattern broken?)"
    bad = [f"{f}: {doc} section {s} does not exist" for f, doc, s in cites if s not in have[doc]]
    assert not bad, "\n".join(bad)


# --------------------------------------------------------------------------- the README
def test_readme_is_short_and_starts_with_the_two_commands():
    lines = (ROOT / "README.md").read_text(encoding="utf-8").splitlines()
    assert len(lines) <= 220, f"README.md has {len(lines)} lines (at most 220: figures go to docs/results.md)"
    head = "\n".join(lines[:40])
    for cmd in ("make run", "make test"):
        assert re.search(rf"^\s*{cmd}\b", head, re.M), f"README.md: `{cmd}` not on a line of its own in the first 40 lines"


@pytest.mark.parametrize("doc", ["docs/design.md", "docs/method.md", "docs/results.md", "docs/p2os.md",
                                 "docs/simulated-world.md"])
def test_the_readme_points_at_each_document(doc):
    assert doc in (ROOT / "README.md").read_text(encoding="utf-8")
