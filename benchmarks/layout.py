"""How easy the house is to walk: the figures of the code's layout, printed.

- **The config's walk:** the modules whose functions receive the run's config (the root
  node, its ``RunConfig`` or a group's schema object), call by call, from
  ``recipes/evaluate.py:evaluate`` until the runner starts its first episode
  (``agent=random``, one episode of task 1-1): the rooms entered, the moves between them, and
  how many moves go back to a room already left.
- **Import circles:** groups of ``swiftsage`` modules that import each other, function
  level imports included (``TYPE_CHECKING`` blocks aside). There should be none.
- **``Any`` at agent seams:** parameters of ``swiftsage.agents`` functions typed ``Any``.
- **Repeated defaults:** keyword defaults in ``src/`` whose name and literal value are also
  a field default of a config schema (the schema is the one place for a default).

    python benchmarks/layout.py
"""

from __future__ import annotations

import ast
import sys
import tempfile
from collections import defaultdict
from dataclasses import MISSING, fields, is_dataclass
from pathlib import Path
from types import FrameType
from typing import Any

from common import ROOT, compose_config

SRC = ROOT / "src" / "swiftsage"
WALKED = ("recipes", "swiftsage")


def module_name(path: Path) -> str:
    parts = path.relative_to(SRC.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _in_type_checking(node: ast.AST, parents: dict[ast.AST, ast.AST]) -> bool:
    while node in parents:
        node = parents[node]
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            return True
    return False


def import_graph() -> dict[str, set[str]]:
    """``module -> the swiftsage modules it imports`` (any level, TYPE_CHECKING aside)."""
    modules = {module_name(p): p for p in SRC.rglob("*.py")}
    graph: dict[str, set[str]] = defaultdict(set)
    for name, path in modules.items():
        tree = ast.parse(path.read_text())
        parents = {child: node for node in ast.walk(tree) for child in ast.iter_child_nodes(node)}
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        for node in ast.walk(tree):
            if _in_type_checking(node, parents):
                continue
            targets: list[str] = []
            if isinstance(node, ast.Import):
                targets = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    base = ".".join(
                        [*package.split(".")[: len(package.split(".")) - node.level + 1], base]
                    ).strip(".")
                targets = [base, *(f"{base}.{alias.name}" for alias in node.names)]
            for target in targets:
                if target in modules and target != name:
                    graph[name].add(target)
    return graph


def circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected groups of more than one module (Tarjan's algorithm)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[list[str]] = []

    def visit(node: str) -> None:
        index[node] = low[node] = len(index)
        stack.append(node)
        for nxt in graph.get(node, ()):
            if nxt not in index:
                visit(nxt)
                low[node] = min(low[node], low[nxt])
            elif nxt in stack:
                low[node] = min(low[node], index[nxt])
        if low[node] == index[node]:
            group = []
            while True:
                member = stack.pop()
                group.append(member)
                if member == node:
                    break
            if len(group) > 1:
                found.append(sorted(group))

    for node in list(graph):
        if node not in index:
            visit(node)
    return found


def any_parameters() -> list[str]:
    """``file:line name`` of every parameter typed ``Any`` in ``swiftsage.agents``."""
    found = []
    for path in sorted((SRC / "agents").glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                arguments = node.args
                for arg in [*arguments.posonlyargs, *arguments.args, *arguments.kwonlyargs]:
                    if arg.annotation is not None and ast.unparse(arg.annotation) == "Any":
                        found.append(f"{path.relative_to(ROOT)}:{node.lineno} {arg.arg}")
    return found


def schema_defaults() -> set[tuple[str, Any]]:
    """``(field, default)`` of every literal field default of the registered schemas."""
    from swiftsage.config.schema import GROUP_SCHEMAS

    seen: set[tuple[str, Any]] = set()
    todo: list[type] = [schema for group in GROUP_SCHEMAS.values() for schema in group.values()]
    done: set[type] = set()
    while todo:
        schema = todo.pop()
        if schema in done or not is_dataclass(schema):
            continue
        done.add(schema)
        for field in fields(schema):
            if field.default is not MISSING and _literal(field.default):
                seen.add((field.name, field.default))
            if field.default_factory is not MISSING:  # type: ignore[misc]
                value = field.default_factory()  # type: ignore[misc]
                if is_dataclass(value):
                    todo.append(type(value))
            if isinstance(field.type, type) and is_dataclass(field.type):
                todo.append(field.type)
    return seen


def _literal(value: Any) -> bool:
    """A value worth counting: a string, or a number other than 0 and 1 (not a bool)."""
    return (
        isinstance(value, str | int | float)
        and not isinstance(value, bool)
        and value not in ("", 0, 1)
    )


def yaml_values() -> set[tuple[str, Any]]:
    """``(key, value)`` of every literal leaf in ``conf/``."""
    import yaml

    seen: set[tuple[str, Any]] = set()

    def walk(node: Any) -> None:
        if isinstance(node, dict):
            for key, value in node.items():
                if _literal(value):
                    seen.add((str(key), value))
                walk(value)
        elif isinstance(node, list):
            for value in node:
                walk(value)

    for path in (ROOT / "conf").rglob("*.yaml"):
        walk(yaml.safe_load(path.read_text()))
    return seen


def repeated_defaults() -> list[str]:
    """Keyword defaults outside the schema modules that repeat a config value (a schema's
    field default or a value in ``conf/``)."""
    schema = {pair for pair in schema_defaults() | yaml_values() if _literal(pair[1])}
    found = []
    for path in sorted(SRC.rglob("*.py")):
        if path.name == "config.py":
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if not isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                continue
            arguments = node.args
            positional = [*arguments.posonlyargs, *arguments.args]
            pairs = list(zip(positional[len(positional) - len(arguments.defaults):],
                             arguments.defaults, strict=True))  # fmt: skip
            pairs += [(a, d) for a, d in zip(arguments.kwonlyargs, arguments.kw_defaults,
                                              strict=True) if d is not None]  # fmt: skip
            for arg, default in pairs:
                if isinstance(default, ast.Constant) and (arg.arg, default.value) in schema:
                    found.append(
                        f"{path.relative_to(ROOT)}:{node.lineno} {arg.arg}={default.value!r}"
                    )
    return found


# the conversion of the root node into its RunConfig: not a room the config is handed to
CONVERSION = ("swiftsage.config.overrides", "swiftsage.mappings", "omegaconf")


def _carries_config(frame: FrameType) -> bool:
    """Whether a call received the run's config: the root node, its :class:`RunConfig`, or
    one of its groups' schema objects (as an argument: a config's own methods do not count)."""
    from omegaconf import DictConfig

    from swiftsage.config.run import RunConfig

    for name, value in frame.f_locals.items():
        if name == "self":  # a method of the config itself: not a room it is handed to
            continue
        module = type(value).__module__
        if isinstance(value, RunConfig) or (is_dataclass(value) and module.startswith("swiftsage.")
                                            and module.endswith(".config")):  # fmt: skip
            return True
        if isinstance(value, DictConfig) and value._get_parent() is None and "agent" in value:
            return True
    return False


def config_walk() -> list[str]:
    """The rooms (modules) the run's config is handed to, from ``evaluate`` to the runner."""
    from recipes.evaluate import evaluate

    rooms: list[str] = []

    def profile(frame: FrameType, event: str, _: Any) -> None:
        if event != "call":
            return
        name = frame.f_globals.get("__name__", "")
        if name.endswith("runner") and frame.f_code.co_name == "_start":
            raise _Arrived
        if name.split(".")[0] not in WALKED or name.startswith(CONVERSION):
            return
        if frame.f_code.co_name in ("typed", "_fill_added") or not _carries_config(frame):
            return
        if not rooms or rooms[-1] != name:
            rooms.append(name)

    class _Arrived(Exception):
        pass

    with tempfile.TemporaryDirectory() as tmp:
        cfg = compose_config(
            "agent=random", "eval.tasks=[1-1]", "eval.variations_per_task=1", "progress=false",
            f"paths.outputs={tmp}", f"paths.artifacts={tmp}",
        )  # fmt: skip
        sys.setprofile(profile)
        try:
            evaluate(cfg, Path(tmp) / "out")
        except _Arrived:
            pass
        finally:
            sys.setprofile(None)
    return rooms


def main() -> None:
    graph = import_graph()
    groups = circles(graph)
    print(f"import circles: {len(groups)}")
    for group in groups:
        print(f"  {' <-> '.join(group)}")
    seams = any_parameters()
    print(f"Any-typed parameters in swiftsage.agents: {len(seams)}")
    for seam in seams:
        print(f"  {seam}")
    repeats = repeated_defaults()
    print(f"keyword defaults repeating a config value: {len(repeats)}")
    for repeat in repeats:
        print(f"  {repeat}")
    rooms = config_walk()
    moves = len(rooms) - 1
    returns = sum(1 for i, room in enumerate(rooms) if room in rooms[: i - 1])
    print(
        f"evaluate -> runner: {len(set(rooms))} rooms, {moves} moves, {returns} back to a room left"
    )
    for room in rooms:
        print(f"  {room}")


if __name__ == "__main__":
    main()
