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
from pathlib import Path

import pytest

from helpers.doc_lines import README, ROOT, commands, compose_line, split_line
from helpers.tiers import COMPOSES_EVERY_OPTION

RUN_COMMANDS = commands("run")
MAKE_COMMANDS = commands("make")


def test_the_docs_show_commands_and_ci_runs_the_readme_test_command():
    assert len(RUN_COMMANDS) > 40 and len(MAKE_COMMANDS) >= 3
    readme = [shlex.split(line, comments=True) for page, line in MAKE_COMMANDS if page == README]
    assert ["make", "test"] in readme and ["make", "quickstart"] in readme
    assert "make test" in (ROOT / ".ci" / "run").read_text().splitlines()


@COMPOSES_EVERY_OPTION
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


def _anchors(page: Path) -> set[str]:
    """The anchors of a docs page: explicit ``{ #id }`` ones and heading slugs."""
    found = set()
    for heading in re.findall(r"^#+ (.+)$", page.read_text(), re.M):
        explicit = re.search(r"\{ #([\w-]+) \}", heading)
        if explicit:
            found.add(explicit.group(1))
        text = re.sub(r"\{.*\}|`", "", heading).strip().lower()
        found.add(re.sub(r"\s+", "-", re.sub(r"[^\w\s-]", "", text)))
    return found


def test_code_and_configs_cite_pages_and_anchors_that_exist():
    cited = re.compile(r"docs/([\w/-]+\.md)(?:#([\w-]+))?")
    sources = [p for d in ("src", "conf", "tests", "examples", "recipes", "benchmarks")
               for p in (ROOT / d).rglob("*") if p.suffix in (".py", ".yaml")]  # fmt: skip
    missing = []
    for source in sources:
        for page, anchor in cited.findall(source.read_text()):
            target = ROOT / "docs" / page
            if not target.exists() or (anchor and anchor not in _anchors(target)):
                missing.append(f"{source.relative_to(ROOT)}: docs/{page}#{anchor}")
    assert not missing, missing


def test_nothing_refers_to_a_path_outside_the_repository():
    # references that point outside the repository
    outside = re.compile(r"\.\./" + "shared" + r"\b|" + "ORIGINAL" + "_CODE")
    files = [p for p in ROOT.rglob("*") if p.is_file() and p.suffix in (".py", ".yaml", ".md")
             and not {".git", ".venv", "site"} & set(p.relative_to(ROOT).parts)]  # fmt: skip
    found = [str(p.relative_to(ROOT)) for p in files if outside.search(p.read_text())]
    assert not found, found


def test_the_readme_links_to_files_that_exist():
    """The README is not part of the site (mkdocs checks the pages' links); its own links."""
    links = re.findall(r"\]\(([^)#:]+)(?:#[\w-]+)?\)", (ROOT / README).read_text())
    assert links and all((ROOT / link).exists() for link in links), links
