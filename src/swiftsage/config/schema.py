"""The schema registry: every config group's schema, registered with Hydra's ConfigStore.

Each schema lives in its layer (``swiftsage.env.config``, ``swiftsage.data.config``, …).
Each YAML option of a group lists the group's ``schema`` first in its ``defaults``, so a
misspelt key or a value of the wrong type fails when the config is composed. A value the
YAML options set lives there only, its meaning in a comment (``MISSING`` in the schema); a
default in a schema is one no option sets.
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
from swiftsage.evaluate.config import EvalConfig, ExplorerConfig
from swiftsage.llm.config import CTranslate2RuntimeConfig, LLMConfig, TransformersRuntimeConfig
from swiftsage.sage.config import PromptConfig
from swiftsage.swift.config import ModelConfig


def register_schemas() -> None:
    """Make each schema available to its group's YAML options as ``schema``."""
    store = ConfigStore.instance()
    store.store(group="env", name="schema", node=EnvConfig)
    store.store(group="data", name="schema", node=DataConfig)
    store.store(group="model", name="schema", node=ModelConfig)
    store.store(group="eval", name="schema", node=EvalConfig)
    store.store(group="switch", name="schema", node=SwitchConfig)
    store.store(group="explorer", name="schema", node=ExplorerConfig)
    store.store(group="llm", name="schema", node=LLMConfig)
    # the in-process runtimes of llm=smollm2_local (llm/runtime/)
    store.store(group="llm/runtime", name="ctranslate2_schema", node=CTranslate2RuntimeConfig)
    store.store(group="llm/runtime", name="transformers_schema", node=TransformersRuntimeConfig)
    store.store(group="prompt", name="schema", node=PromptConfig)
    store.store(group="prompt", name="saycan_schema", node=SayCanPromptConfig)
    store.store(group="prompt", name="react_schema", node=ReActPromptConfig)  # and Reflexion
    for name, schema in AGENT_SCHEMAS.items():
        store.store(group="agent", name=name, node=schema)
    # the baselines' rule presets (agent/rules/<agent>_paper, <agent>_original)
    store.store(group="agent/rules", name="swift_only_schema", node=SwiftOnlyRulesConfig)
    store.store(group="agent/rules", name="saycan_schema", node=SayCanRulesConfig)
    store.store(group="agent/rules", name="react_schema", node=ReActRulesConfig)
    store.store(group="agent/rules", name="reflexion_schema", node=ReflexionRulesConfig)
