"""The schema registry: every config group's schema, registered with Hydra's ConfigStore.

Each schema lives in its layer (``swiftsage.env.config``, ``swiftsage.data.config``, …) and
is stored under ``schemas/<group>``, out of the group's own options (``agent=…`` never
offers a schema). Each YAML option of a group lists its schema first in its ``defaults``
(``/schemas/<group>/<name>@_here_``), so a misspelt key or a value of the wrong type fails
when the config is composed. A value the YAML options set lives there only, its meaning in
a comment (``MISSING`` in the schema); a default in a schema is one no option sets.
"""

from __future__ import annotations

from hydra.core.config_store import ConfigStore

from swiftsage.agents.config import AGENT_SCHEMAS, SwitchConfig
from swiftsage.baselines.config import (
    ReActPromptConfig,
    ReActRulesConfig,
    ReflexionRulesConfig,
    SayCanPromptConfig,
    SayCanRulesConfig,
    SwiftOnlyRulesConfig,
)
from swiftsage.data.config import DataConfig
from swiftsage.env.config import EnvConfig
from swiftsage.evaluate.config import EvalConfig, ExplorerConfig, ExportConfig
from swiftsage.improve.config import ImproveConfig
from swiftsage.llm.config import CTranslate2RuntimeConfig, LLMConfig, TransformersRuntimeConfig
from swiftsage.sage.config import PromptConfig
from swiftsage.serve.config import ServeConfig
from swiftsage.swift.config import ModelConfig

SCHEMA_ROOT = "schemas"
# each schema-typed group's schemas by name (a group's options each pick one)
GROUP_SCHEMAS: dict[str, dict[str, type]] = {
    "env": {"schema": EnvConfig},
    "data": {"schema": DataConfig},
    "model": {"schema": ModelConfig},
    "eval": {"schema": EvalConfig},
    "switch": {"schema": SwitchConfig},
    "explorer": {"schema": ExplorerConfig},
    "serve": {"schema": ServeConfig},
    "export": {"schema": ExportConfig},
    "improve": {"schema": ImproveConfig},  # recipe=improve
    "llm": {"schema": LLMConfig},
    # the in-process runtimes of llm=smollm2_local (llm/runtime/)
    "llm/runtime": {
        "ctranslate2_schema": CTranslate2RuntimeConfig,
        "transformers_schema": TransformersRuntimeConfig,
    },
    "prompt": {
        "schema": PromptConfig,
        "saycan_schema": SayCanPromptConfig,
        "react_schema": ReActPromptConfig,  # and Reflexion
    },
    "agent": dict(AGENT_SCHEMAS),
    # the baselines' rule presets (agent/rules/<agent>_paper, <agent>_original)
    "agent/rules": {
        "swift_only_schema": SwiftOnlyRulesConfig,
        "saycan_schema": SayCanRulesConfig,
        "react_schema": ReActRulesConfig,
        "reflexion_schema": ReflexionRulesConfig,
    },
}


def register_schemas() -> None:
    """Make each schema available to its group's YAML options as
    ``/schemas/<group>/<name>``."""
    store = ConfigStore.instance()
    for group, schemas in GROUP_SCHEMAS.items():
        for name, schema in schemas.items():
            store.store(group=f"{SCHEMA_ROOT}/{group}", name=name, node=schema)
