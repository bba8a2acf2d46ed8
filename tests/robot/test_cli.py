"""`python -m robot`: only commands that exist are listed, and a listed command that does not
import is an error (exit 1, one line naming the module), never silently left out; the README
and the Makefile advertise only what exists."""
import re
import subprocess
import sys
from pathlib import Path

import pytest

import robot.__main__ as cli

ROOT = Path(__file__).resolve().parents[2]


def test_every_listed_command_has_its_module_and_is_in_the_help():
    for name, (modname, _) in cli.COMMANDS.items():
        assert (ROOT / "robot" / "commands" / f"{modname}.py").is_file(), name
    r = subprocess.run([sys.executable, "-m", "robot", "--help"], cwd=ROOT, capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 0
    block = r.stdout.split("COMMAND\n", 1)[1].split("\noptions:", 1)[0]
    listed = set(re.findall(r"^    ([\w-]+)", block, re.M))
    assert listed == set(cli.COMMANDS)


def test_a_listed_command_without_its_module_is_an_error_naming_the_module(monkeypatch, capsys):
    monkeypatch.setitem(cli.COMMANDS, "collect-xx", ("collect_xx", "a command nobody built"))
    assert cli.main(["run", "--help"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert "collect-xx" in err[0] and "robot.commands.collect_xx" in err[0]


def test_a_listed_command_whose_module_fails_to_import_is_an_error_naming_it(monkeypatch, capsys, tmp_path):
    import robot.commands

    (tmp_path / "broken_cmd.py").write_text("import no_such_package_for_pta_tests\n")
    monkeypatch.setattr(robot.commands, "__path__", [*robot.commands.__path__, str(tmp_path)])
    monkeypatch.setitem(cli.COMMANDS, "broken", ("broken_cmd", "imports what is not installed"))
    monkeypatch.delitem(sys.modules, "robot.commands.broken_cmd", raising=False)
    assert cli.main(["broken"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert "robot.commands.broken_cmd" in err[0] and "no_such_package_for_pta_tests" in err[0]


def _readme() -> str:
    return (ROOT / "README.md").read_text(encoding="utf-8")


def _make_targets() -> set[str]:
    text = (ROOT / "Makefile").read_text(encoding="utf-8")
    return set(re.findall(r"^([\w-]+):", text, re.M))


def test_readme_command_table_is_the_list_of_commands():
    table = _readme().split("## Commands", 1)[1].split("\n## ", 1)[0]
    rows = re.findall(r"^\| `([\w-]+)", table, re.M)
    assert set(rows) == set(cli.COMMANDS)


def test_readme_and_makefile_mention_only_targets_and_commands_that_exist():
    targets = _make_targets()
    for t in re.findall(r"`make ([\w-]+)", _readme()):
        assert t in targets, f"README mentions make {t}"
    for cmd in re.findall(r"-m robot ([\w-]+)", (ROOT / "Makefile").read_text() + _readme()):
        assert cmd in cli.COMMANDS, f"-m robot {cmd}"
    phony = set(re.search(r"^\.PHONY:(.*)$", (ROOT / "Makefile").read_text(), re.M).group(1).split())
    assert phony <= targets
    # scripts outside the project call these
    assert {"bench", "models", "test", "run"} <= targets


@pytest.mark.parametrize("target, module", [("bench", "tools.bench"), ("models", "tools.make_models")])
def test_make_targets_call_the_entry_modules(target, module):
    r = subprocess.run(["make", "-n", target], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert f"-m {module} " in r.stdout or r.stdout.rstrip().endswith(f"-m {module}")
