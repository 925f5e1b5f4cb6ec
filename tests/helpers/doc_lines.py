"""``python run.py`` and ``make`` lines of the README and docs/, and composing them as
``run.py`` would (nothing runs); used by ``test_docs_commands`` and ``test_tutorials``."""

from __future__ import annotations

import re
import shlex
from collections.abc import Callable

from hydra.core.override_parser.overrides_parser import OverridesParser
from omegaconf import DictConfig, OmegaConf

from helpers.paths import ROOT

README = "README.md"
CONF = ROOT / "conf"
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
FENCE = re.compile(r"^(\s*)```")
INLINE = re.compile(r"`((?:python run\.py|make) [^`]+)`")
FLAGS = {"-m", "--multirun", "--cfg", "job", "all", "hydra", "--help"}  # run.py's own flags


def code_lines(text: str) -> list[str]:
    """Lines of fenced code blocks (continuations joined) and inline code spans."""
    lines, fenced, pending = [], False, ""
    for raw in text.splitlines():
        if FENCE.match(raw):
            fenced, pending = not fenced, ""
            continue
        if fenced:
            line = pending + raw.strip()
            if line.endswith("\\"):
                pending = line[:-1] + " "
                continue
            pending = ""
            lines.append(line)
        else:
            lines.extend(INLINE.findall(raw))
    return lines


def commands(kind: str) -> list[tuple[str, str]]:
    """(page, command line) for every ``python run.py`` or ``make`` line of the docs."""
    prefix = "python run.py" if kind == "run" else "make "
    found: dict[str, tuple[str, str]] = {}
    for page in PAGES:
        for line in code_lines(page.read_text()):
            if line.startswith(prefix):
                command = " ".join(shlex.split(line, comments=True))  # one per distinct command
                found.setdefault(command, (page.relative_to(ROOT).as_posix(), line))
    return sorted(found.values())


def split_line(line: str) -> tuple[list[str], list[tuple[str, object]]]:
    """A ``python run.py`` line as (what composition needs: group choices, experiments,
    ``+``/``++``/``~`` and ``hydra`` overrides; the plain ``key=value`` overrides, parsed).

    Plain values are applied to the composed config as Hydra applies them (``OmegaConf.update``
    on the typed config), so commands that differ only in values share one composition. A
    sweep stands for its first value, and each option a sweep names must exist.
    """
    words = [w for w in shlex.split(line, comments=True)[2:] if w not in FLAGS]
    groups = {p.relative_to(CONF).as_posix() for p in CONF.rglob("*") if p.is_dir()}
    compose_with: list[str] = []
    values: list[tuple[str, object]] = []
    for word, override in zip(words, OverridesParser.create().parse_overrides(words), strict=True):
        key = override.get_key_element().lstrip("+~")
        is_group = key in groups or key.startswith("hydra/") or key == "experiment"
        choices = list(override.sweep_string_iterator()) if override.is_sweep_override() else []
        if is_group and choices:
            missing = [c for c in choices if not (CONF / key / f"{c}.yaml").exists()]
            assert not missing, f"{line!r}: no option {missing} in conf/{key}/"
        if choices:
            word = f"{override.get_key_element()}={choices[0]}"
            override = OverridesParser.create().parse_overrides([word])[0]
        if is_group or word.startswith(("+", "~", "hydra")):
            compose_with.append(word.replace("file://examples/", f"file://{ROOT}/examples/"))
        else:
            values.append((key, override.value()))
    return compose_with, values


def compose_line(line: str, compose_cfg: Callable[..., DictConfig]) -> DictConfig:
    """The root config of a ``python run.py`` line, composed in-process (nothing runs)."""
    compose_with, values = split_line(line)
    cfg = compose_cfg(*compose_with)
    for key, value in values:
        OmegaConf.update(cfg, key, value, merge=True)  # struct: an unknown key raises
    return cfg
