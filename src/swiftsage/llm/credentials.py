"""API keys come from environment variables only, and never leave the process.

:func:`read_api_key` reads the variable an ``llm/`` option names (failing early, naming it);
:func:`redact_secrets` turns a config into a plain container fit for saving or logging.
"""

from __future__ import annotations

import os
import re
from collections.abc import Mapping
from typing import Any

from omegaconf import DictConfig, ListConfig, OmegaConf

from swiftsage.llm.errors import MissingCredentials

REDACTED = "***"
# key names whose values are secrets (``api_key_env`` holds a variable *name*: not secret)
_SECRET_KEY = re.compile(
    r"(?i)(^|_)(api_?key|secret|password|passwd|token|access_token|credentials?)$"
)
_SECRET_ENV = re.compile(r"(?i)(KEY|TOKEN|SECRET|PASSWORD)")
_MIN_SECRET_LEN = 8


def read_api_key(option: str, model: str, env_var: str | None) -> str | None:
    """The key in ``env_var`` (``None`` when the option needs none).

    Raises :class:`MissingCredentials` naming the variable when it is unset or empty.
    """
    if env_var is None:
        return None
    value = os.environ.get(env_var, "").strip()
    if not value:
        raise MissingCredentials(
            f"llm={option} (model {model}) reads its API key from the environment variable "
            f"{env_var}, which is not set: `export {env_var}=...`, or choose an option that "
            "needs no key (llm=ollama, llm=vllm, llm=smollm2_local)"
        )
    return value


def _secret_values() -> list[str]:
    """Values of the environment's secret-looking variables, longest first."""
    values = {
        value
        for name, value in os.environ.items()
        if _SECRET_ENV.search(name) and len(value) >= _MIN_SECRET_LEN
    }
    return sorted(values, key=len, reverse=True)


def redact_secrets(
    config: DictConfig | ListConfig | Mapping | list, *, resolve: bool = True
) -> Any:
    """A plain copy of ``config`` with secrets replaced by ``***``.

    Values under secret-looking keys (``api_key``, ``token``, ``password``…) are replaced,
    and so is any occurrence of a secret environment variable's value anywhere in a string
    (e.g. a key interpolated with ``${oc.env:OPENAI_API_KEY}``).
    """
    plain: Any = config
    if isinstance(config, DictConfig | ListConfig):
        plain = OmegaConf.to_container(config, resolve=resolve, enum_to_str=True)
    return _redact(plain, _secret_values())


def _redact(value: Any, secrets: list[str]) -> Any:
    if isinstance(value, Mapping):
        return {
            key: REDACTED
            if _SECRET_KEY.search(str(key)) and value[key] not in (None, "")
            else _redact(value[key], secrets)
            for key in value
        }
    if isinstance(value, list | tuple):
        return [_redact(item, secrets) for item in value]
    if isinstance(value, str):
        for secret in secrets:
            value = value.replace(secret, REDACTED)
    return value
