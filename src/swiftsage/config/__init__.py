"""Config schemas and helpers."""

from swiftsage.config.schema import DataConfig, DataFormat, EnvConfig, register_schemas

__all__ = ["DataConfig", "DataFormat", "EnvConfig", "register_schemas"]
