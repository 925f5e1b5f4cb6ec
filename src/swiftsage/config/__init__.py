"""The config layer: the schema registry; a run's config as typed objects and its paths."""

from swiftsage.config.schema import register_schemas

__all__ = ["register_schemas"]
