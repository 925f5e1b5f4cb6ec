"""The library's layers only point down: no module imports from a layer above its own.

A part of ``src/swiftsage`` (a subpackage, or a top-level module) may import the parts of
the layers before its own in :data:`LAYERS`, never a part of its own layer or of a later
one; the modules of one subpackage import one another freely. Every import counts: at
module level, inside a function, or under ``TYPE_CHECKING``. The recipes sit above the
whole library, so nothing in it imports them.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from helpers.paths import ROOT

SRC = ROOT / "src" / "swiftsage"

LAYERS: tuple[tuple[str, ...], ...] = (
    ("errors",),  # the project's exception types
    # small utilities of one job each
    ("answer_lines", "classes", "hashing", "jsonl", "mappings", "phrases", "tasks", "templates"),
    ("env",),  # the simulator, the episode view and step protocol, action grounding
    ("data",),  # selection, gold collection, Swift formats, demonstrations
    ("llm", "rules"),  # the LLM client, with secret redaction; the released code's rules
    ("swift", "sage"),  # the fast and the slow module: neither knows the other
    ("baselines",),  # the prompting baselines' parts
    ("agents",),  # policies that decide one action at a time
    ("evaluate",),  # the episode loop, records, results, reports
    ("serve",),  # the worlds over HTTP (AgentGym's env-server API)
    ("improve",),  # the play → harvest → fine-tune loop over the evaluator and Swift
    # the schema registry: gathers every layer's config types for Hydra; only the
    # recipes, the entry point, tests and benchmarks import it
    ("config",),
    ("plan",),  # a recipe's plan and preflight checks, over the typed run config
)
RANK = {part: rank for rank, parts in enumerate(LAYERS) for part in parts}


def parts_of(root: Path) -> set[str]:
    """The subpackages and top-level modules of the package at ``root``."""
    return {
        p.stem if p.is_file() else p.name
        for p in root.iterdir()
        if (p.suffix == ".py" and p.name != "__init__.py") or (p / "__init__.py").is_file()
    }


def _module_name(path: Path, root: Path) -> list[str]:
    parts = list(path.relative_to(root).with_suffix("").parts)
    return parts[:-1] if parts[-1] == "__init__" else parts


def imported_parts(path: Path, root: Path) -> list[tuple[int, str]]:
    """``(line, part)`` for each import in ``path`` of a part of the package at ``root``
    (or of the recipes, as ``recipes``), relative imports resolved."""
    package = root.name
    here = _module_name(path, root)
    base = here if path.name == "__init__.py" else here[:-1]
    found: list[tuple[int, str]] = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level:
            up = base[: len(base) - (node.level - 1)]
            names = [".".join([package, *up, *([node.module] if node.module else [])])]
            if not up and not node.module:  # from . import x: x is the part
                names = [f"{package}.{alias.name}" for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            names = [node.module or ""]
            if node.module == package:  # from swiftsage import x
                names = [f"{package}.{alias.name}" for alias in node.names]
        else:
            continue
        for name in names:
            head, _, rest = name.partition(".")
            if head == package and rest:
                found.append((node.lineno, rest.split(".")[0]))
            elif head == "recipes":
                found.append((node.lineno, "recipes"))
    return found


def upward_imports(root: Path, ranks: dict[str, int]) -> list[str]:
    """Every import in the package at ``root`` of its own layer's peers, of a higher
    layer, or of the recipes, as ``file:line: part -> part``."""
    problems: list[str] = []
    for path in sorted(root.rglob("*.py")):
        own = _module_name(path, root)
        if not own:  # the package's own __init__
            continue
        for line, target in imported_parts(path, root):
            if target == own[0]:
                continue
            if target not in ranks or ranks[target] >= ranks[own[0]]:
                problems.append(f"{path.relative_to(root)}:{line}: {own[0]} -> {target}")
    return problems


def test_every_part_of_the_library_has_a_layer() -> None:
    assert parts_of(SRC) == set(RANK), "add the part to LAYERS, or remove it from LAYERS"


def test_no_module_imports_from_its_own_layer_or_above() -> None:
    assert upward_imports(SRC, RANK) == []


@pytest.mark.parametrize(
    "source, found",
    [
        ("from swiftsage.evaluate.play.runner import Evaluator", ["1: env -> evaluate"]),
        ("import swiftsage.data.formats", ["1: env -> data"]),
        ("def f():\n    from swiftsage.agents import base", ["2: env -> agents"]),
        ("from swiftsage import config", ["1: env -> config"]),
        ("from .. import llm", ["1: env -> llm"]),
        ("from recipes.evaluate import evaluate", ["1: env -> recipes"]),
        ("from ..errors import ConfigError", []),
        ("from .view import EnvView", []),
    ],
)
def test_the_check_finds_an_import_from_above(tmp_path: Path, source: str, found: list) -> None:
    root = tmp_path / "swiftsage"
    for part in ("env", "data", "agents", "llm", "evaluate", "config"):
        (root / part).mkdir(parents=True)
        (root / part / "__init__.py").write_text("")
    (root / "__init__.py").write_text("")
    (root / "errors.py").write_text("")
    (root / "env" / "view.py").write_text("")
    (root / "env" / "episode.py").write_text(source + "\n")
    assert upward_imports(root, RANK) == [f"env/episode.py:{line}" for line in found]


def test_peers_in_one_layer_do_not_import_each_other(tmp_path: Path) -> None:
    root = tmp_path / "swiftsage"
    for part in ("swift", "sage"):
        (root / part).mkdir(parents=True)
        (root / part / "__init__.py").write_text("")
    (root / "__init__.py").write_text("")
    (root / "swift" / "policy.py").write_text("from swiftsage.sage.sage import Sage\n")
    assert upward_imports(root, RANK) == ["swift/policy.py:1: swift -> sage"]
