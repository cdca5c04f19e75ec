"""Every ``ukc`` command of the README runs as written (issue 20): the shell blocks' commands,
continuation lines joined and comments dropped, run from a directory holding the project's
``examples/`` (so the paths are the README's), each ending with its documented exit code and
no error.  The commands that need a running service or a database of their own (``serve``,
``worker``, ``db``, ``keys``, ``--url``) are exercised by their own tests
(``test_faults``, ``test_storage``, ``test_operations``, ``test_check_jobs``)."""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
NEEDS_A_SERVICE = ("serve", "worker", "db", "keys")
VERDICT_COMMANDS = ("check", "transit", "encounter")
"""Commands whose documented exit codes are 0 (go / pass) or 3 (no-go / fail)."""


def readme_commands() -> list[str]:
    text = (REPO / "README.md").read_text()
    commands = []
    for block in re.findall(r"```(?:bash|sh|console)\n(.*?)```", text, flags=re.S):
        joined = re.sub(r"\\\n\s*", " ", block)
        for line in joined.splitlines():
            command = line.split(" #")[0].strip()
            if not command.startswith("ukc "):
                continue
            words = shlex.split(command)
            if words[1] in NEEDS_A_SERVICE or "--url" in words:
                continue
            commands.append(command)
    return list(dict.fromkeys(commands))  # each once


COMMANDS = readme_commands()


def test_the_readme_has_the_commands_it_shows():
    names = {shlex.split(c)[1] for c in COMMANDS}
    assert {"check", "transit", "hulls", "squat", "encounter", "batch", "panel-run"} <= names


@pytest.mark.slow
@pytest.mark.parametrize("command", COMMANDS)
def test_a_readme_command_runs_as_written(command, tmp_path):
    (tmp_path / "examples").symlink_to(REPO / "examples")
    words = shlex.split(command)
    run = subprocess.run([sys.executable, "-m", "app.cli", *words[1:]], cwd=tmp_path,
                         capture_output=True, text=True, timeout=1800)  # a hang guard only
    allowed = (0, 3) if words[1] in VERDICT_COMMANDS else (0,)
    assert run.returncode in allowed, run.stderr
    assert "Traceback" not in run.stderr and not run.stderr.startswith("error:"), run.stderr
    for i, word in enumerate(words):  # every file the command was asked to write is there
        if word in ("-o", "--csv", "--plot") and i + 1 < len(words):
            assert (tmp_path / words[i + 1]).stat().st_size > 0, word
