"""Starting a real episode for an agent in tests, as the evaluator does."""

from __future__ import annotations

from swiftsage.agents.base import EpisodeInfo
from swiftsage.env.episode import EpisodeSpec, start_episode
from swiftsage.env.session import episode_seed
from swiftsage.env.view import EnvView
from swiftsage.tasks import get_task


def start_for(session, agent, task_id: str = "4-2", variation: int = 225) -> EnvView:
    """Load ``variation`` of ``task_id`` (``easy``, 100 steps) and reset ``agent`` on it."""
    view = start_episode(session, EpisodeSpec(task_id, variation, "easy", 100))
    task = get_task(task_id)
    info = EpisodeInfo(task, variation, view.task_description, episode_seed(task, variation))
    agent.reset(info, view)
    return view
