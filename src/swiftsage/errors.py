"""Errors that explain a problem to the user; ``run.py`` prints them as one line."""


class SwiftsageError(Exception):
    """Base class for errors caused by the user's input or machine, not by a bug."""


class ConfigError(SwiftsageError, ValueError):
    """A config value is invalid (unknown option, out of range, inconsistent)."""


class UnwritableError(SwiftsageError, OSError):
    """A file or folder the run must write to cannot be written."""


def unwritable(path: object, err: BaseException | str, moved_by: str) -> UnwritableError:
    """The one-line error for ``path`` that cannot be written: its path, the reason, and
    the setting (``moved_by``) that puts it elsewhere."""
    reason = str(err).strip().splitlines()[0] if str(err).strip() else type(err).__name__
    return UnwritableError(
        f"cannot write {path} ({reason}): make it writable, or move it with {moved_by}"
    )
