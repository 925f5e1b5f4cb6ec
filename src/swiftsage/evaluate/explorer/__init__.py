"""The trajectory explorer: a static HTML page per run (``explorer.html``) and an index over
runs (``recipe=report``), with failure tags computed from the episode records."""

from swiftsage.evaluate.explorer.page import oracle_runs, write_explorer, write_index
from swiftsage.evaluate.explorer.tags import Tag, TagRules, episode_tags

__all__ = ["Tag", "TagRules", "episode_tags", "oracle_runs", "write_explorer", "write_index"]
