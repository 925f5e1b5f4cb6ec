"""The ScienceWorld layer: one simulator session per JVM, and a pool of them."""

from swiftsage.env.config import EnvConfig
from swiftsage.env.pool import EnvPool, JobResult, open_pool
from swiftsage.env.records import StepRecord
from swiftsage.env.session import (
    LOOK_AROUND,
    JvmOptions,
    ScienceWorldSession,
    SimulatorDied,
    SimulatorError,
    jvm_options,
    room_of,
    validate_simplifications,
)
from swiftsage.env.splits import Splits, describe_task, splits_of, task_splits
from swiftsage.env.validity import ParserTable, Trigger, simulator_text

__all__ = [
    "LOOK_AROUND",
    "EnvConfig",
    "EnvPool",
    "JobResult",
    "JvmOptions",
    "ParserTable",
    "ScienceWorldSession",
    "SimulatorDied",
    "SimulatorError",
    "Splits",
    "StepRecord",
    "Trigger",
    "describe_task",
    "jvm_options",
    "open_pool",
    "room_of",
    "simulator_text",
    "splits_of",
    "task_splits",
    "validate_simplifications",
]
