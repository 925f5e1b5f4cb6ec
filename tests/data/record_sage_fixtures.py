"""Re-record the Sage test fixtures with the real simulator.

    python tests/data/record_sage_fixtures.py

- ``sage_episode.json``: a short scripted episode of task 2-1 (a dev variation, the paper's
  ``easy`` setting) with a failed and an unknown action, a focus and three rooms: the state
  the golden prompt renders use.
- ``trajectories/train/2-1.jsonl``: two gold replays of train variations of 2-1, the demo
  source (looks and inventories blanked to keep the file small; demos use actions only).
"""

from __future__ import annotations

import json
import sys
from dataclasses import replace
from pathlib import Path

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE.parent))
from shipped import shipped  # noqa: E402 (tests/shipped.py)
from swiftsage.data.collect import GoldJob, replay_gold  # noqa: E402
from swiftsage.env import ScienceWorldSession, jvm_options  # noqa: E402
from swiftsage.tasks import get_task  # noqa: E402

ACTIONS = [
    "teleport to kitchen",
    "look around",
    "pick up thermometer",
    "open thermometer",
    "focus on thermometer",
    "teleport to living room",
    "pick up unknown substance",
    "look around",
]


def main() -> None:
    task = get_task("2-1")
    with ScienceWorldSession(jvm_options(shipped().env)) as session:
        session.load(task, 0)
        dev = session.split_variations("dev")[0]
        train = session.split_variations("train")[:2]
        session.load(task, dev, simplifications="easy")
        steps = [session.step(action).to_dict() for action in ACTIONS]
        episode = {
            "task_id": task.task_id,
            "variation": dev,
            "task_description": session.task_description(),
            "steps": steps,
            "look": session.look(),
            "inventory": session.inventory(),
        }
        (HERE / "sage_episode.json").write_text(json.dumps(episode, indent=1) + "\n")
        shard = HERE / "trajectories" / "train" / f"{task.task_id}.jsonl"
        shard.parent.mkdir(parents=True, exist_ok=True)
        lines = []
        for variation in train:
            trajectory, _ = replay_gold(
                session, GoldJob(task.task_id, variation, "train", "", 10_000, 3)
            )
            steps = tuple(replace(s, look="", inventory="") for s in trajectory.steps)
            lines.append(json.dumps(replace(trajectory, steps=steps).to_dict()) + "\n")
        shard.write_text("".join(lines))


if __name__ == "__main__":
    main()
