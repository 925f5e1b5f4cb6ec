"""The ScienceWorld layer: one simulator session per JVM, and a pool of them."""

from swiftsage.env.pool import EnvPool, JobResult
from swiftsage.env.records import StepRecord
from swiftsage.env.session import (
    JvmOptions,
    ScienceWorldSession,
    SimulatorDied,
    SimulatorError,
    room_of,
    validate_simplifications,
)
from swiftsage.env.validity import ParserTable, Trigger, simulator_text

__all__ = [
    "EnvPool",
    "JobResult",
    "JvmOptions",
    "ParserTable",
    "ScienceWorldSession",
    "SimulatorDied",
    "SimulatorError",
    "StepRecord",
    "Trigger",
    "room_of",
    "simulator_text",
    "validate_simplifications",
]
