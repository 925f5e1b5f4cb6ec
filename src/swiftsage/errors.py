"""Errors that explain a problem to the user; ``run.py`` prints them as one line."""


class SwiftsageError(Exception):
    """Base class for errors caused by the user's input or machine, not by a bug."""


class ConfigError(SwiftsageError, ValueError):
    """A config value is invalid (unknown option, out of range, inconsistent)."""
