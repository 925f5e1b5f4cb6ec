"""Named Jinja2 templates from a ``prompt/`` option, rendered strictly.

Python only passes data; every word the LLM reads comes from the option's templates.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import jinja2

from swiftsage.errors import ConfigError

Message = dict[str, str]


def prompt_name(cfg: Any) -> str:
    """``react_paper@v1``: a prompt option's name and version, for errors and records."""
    return f"{cfg.name}@v{cfg.version}"


class TemplateSet:
    """The templates ``keys`` of ``source`` (attributes holding Jinja2 source).

    ``name`` (``react_paper@v1``) and ``path`` (``prompt.subgoals.``) label errors.
    """

    def __init__(self, source: Any, keys: Sequence[str], name: str, path: str = "prompt.") -> None:
        env = jinja2.Environment(
            undefined=jinja2.StrictUndefined,
            trim_blocks=True,
            lstrip_blocks=True,
            autoescape=False,
        )
        self.name = name
        self.path = path
        self._templates: dict[str, jinja2.Template] = {}
        for key in keys:
            text = getattr(source, key)
            if not text:
                raise ConfigError(f"{path}{key} ({name}) is empty")
            try:
                self._templates[key] = env.from_string(text)
            except jinja2.TemplateSyntaxError as err:
                raise ConfigError(f"{path}{key} ({name}), line {err.lineno}: {err}") from err

    def render(self, key: str, **context: Any) -> str:
        try:
            return self._templates[key].render(**context).strip()
        except jinja2.UndefinedError as err:
            raise ConfigError(
                f"{self.path}{key} ({self.name}) uses an unknown variable: {err}"
            ) from err

    def messages(self, key: str, **context: Any) -> list[Message]:
        """``[system, user]`` chat messages: the ``system`` template, then ``key``."""
        return [
            {"role": "system", "content": self.render("system", **context)},
            {"role": "user", "content": self.render(key, **context)},
        ]
