"""Config schemas and helpers."""

from swiftsage.config.schema import DataConfig, EnvConfig, register_schemas

__all__ = ["DataConfig", "EnvConfig", "register_schemas"]
