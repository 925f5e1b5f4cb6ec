"""Every command the README and docs/ show still composes: docs that cannot rot.

Each ``python run.py …`` line (in a code block or inline code) is composed with Hydra
in-process, as ``--cfg job`` would (nothing runs); a sweep is composed with the first value
of each swept key, and every option a sweep names must exist; a line that adds
``hydra.searchpath`` (the tutorials' ``examples/conf``) is read from the repository root.
Each ``make …`` line must name a target of the Makefile.
"""

from __future__ import annotations

import re
import shlex

import pytest

from doc_lines import README, ROOT, commands, compose_line, split_line

RUN_COMMANDS = commands("run")
MAKE_COMMANDS = commands("make")


def test_the_docs_show_commands_and_ci_runs_the_readme_test_command():
    assert len(RUN_COMMANDS) > 40 and len(MAKE_COMMANDS) >= 3
    readme = [shlex.split(line, comments=True) for page, line in MAKE_COMMANDS if page == README]
    assert ["make", "test"] in readme and ["make", "quickstart"] in readme
    assert "make test" in (ROOT / ".ci" / "run").read_text().splitlines()


@pytest.mark.parametrize(("page", "line"), RUN_COMMANDS, ids=[c[14:60] for _, c in RUN_COMMANDS])
def test_every_run_command_composes(page, line, compose_cfg):
    try:
        compose_line(line, compose_cfg)
    except Exception as err:  # any composition error is the finding
        pytest.fail(f"{page}: `{line}` no longer composes: {type(err).__name__}: {err}")


def test_every_make_command_names_a_target():
    targets = set(re.findall(r"^([a-z][a-z-]*):", (ROOT / "Makefile").read_text(), re.M))
    stale = [(page, line) for page, line in MAKE_COMMANDS if shlex.split(line)[1] not in targets]
    assert not stale, f"make targets that do not exist: {stale}"


def test_a_stale_override_is_caught(compose_cfg):
    """The check can fail: a misspelt key or option does not compose."""
    with pytest.raises(Exception, match=r"eval\.step_limt"):
        compose_line("python run.py recipe=evaluate eval.step_limt=3", compose_cfg)
    with pytest.raises(Exception, match="Value 'many' of type 'str' could not be converted"):
        compose_line("python run.py recipe=evaluate eval.step_limit=many", compose_cfg)
    with pytest.raises(AssertionError, match="no option"):
        split_line("python run.py -m agent=random,randm")
