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

__all__ = [
    "EnvPool",
    "JobResult",
    "JvmOptions",
    "ScienceWorldSession",
    "SimulatorDied",
    "SimulatorError",
    "StepRecord",
    "room_of",
    "validate_simplifications",
]
