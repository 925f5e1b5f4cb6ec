"""Episodes as chat-format training data: FastChat, AgentGym's AgentTraj, OpenAI messages.

An episode becomes one conversation: the instructions and the task with its first
observation from the user, then each action from the assistant (``Action: …``) answered
by the observation it got (``Observation: …``); it ends with the last action. The three
formats differ only in how turns are written:

* ``fastchat`` (FastChat, as ETO trains on it): ``conversations`` of ``from``
  (``human`` / ``gpt``) and ``value``, the instructions in the first human turn;
* ``agenttraj`` (AgentGym's AgentTraj): the same turns with ``loss`` (``None`` for the
  environment's, ``True`` for actions, ``False`` for the acknowledgement after the
  instructions that opens AgentGym's conversations);
* ``openai`` (chat fine-tuning): ``messages`` of ``role`` (``system`` / ``user`` /
  ``assistant``) and ``content``.

Every item also carries where it came from and what it is: task, variation, split,
simplifications, source, agent and score.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from enum import StrEnum
from typing import Any

from swiftsage.data.trajectories import Trajectory
from swiftsage.tasks import get_task

INSTRUCTIONS = (
    "You are an agent in ScienceWorld, a text-based simulator of science experiments. Each "
    "turn you read an observation and reply with one action, written the way the simulator "
    "reads it, e.g. `look around`, `open door to kitchen`, `pick up thermometer`, "
    "`focus on red box`, `wait1`."
)
ACKNOWLEDGEMENT = "OK. I will reply with one action per turn."
ACTION_PREFIX = "Action: "
OBSERVATION_PREFIX = "Observation: "


class ChatFormat(StrEnum):
    """The chat layouts an export writes."""

    fastchat = "fastchat"  # FastChat / ETO: conversations of from/value
    agenttraj = "agenttraj"  # AgentGym AgentTraj: conversations of from/loss/value
    openai = "openai"  # OpenAI chat fine-tuning: messages of role/content


@dataclass(frozen=True)
class ChatEpisode:
    """One played episode, as much of it as a conversation needs."""

    source: str  # "oracle", or the run folder the episode was recorded in
    agent: str
    task_id: str
    variation: int
    split: str  # the simulator's split of the variation
    simplifications: str
    task_description: str
    opening: str  # the observation after loading: the first room's description
    turns: tuple[tuple[str, str], ...]  # (action sent, observation it got)
    score: int

    @property
    def item_id(self) -> str:
        return f"{self.source}/{self.task_id}/{self.variation}"

    def metadata(self) -> dict[str, Any]:
        return {
            "task_id": self.task_id,
            "task_name": get_task(self.task_id).sw_name,
            "variation": self.variation,
            "split": self.split,
            "simplifications": self.simplifications,
            "source": self.source,
            "agent": self.agent,
            "score": self.score,
        }

    def texts(self) -> list[str]:
        """The conversation's turns after the instructions: user, assistant, user, …,
        ending with the last action."""
        turns = [f"Task: {self.task_description}\n\n{OBSERVATION_PREFIX}{self.opening}"]
        for i, (action, observation) in enumerate(self.turns):
            turns.append(ACTION_PREFIX + action)
            if i + 1 < len(self.turns):
                turns.append(OBSERVATION_PREFIX + observation)
        return turns


def oracle_episode(trajectory: Trajectory, split: str) -> ChatEpisode:
    """A gold replay; its first observation is the look before the first action."""
    return ChatEpisode(
        source="oracle", agent="oracle", task_id=trajectory.task_id,
        variation=trajectory.variation, split=split,
        simplifications=trajectory.simplifications,
        task_description=trajectory.task_description, opening=trajectory.steps[0].look,
        turns=tuple((s.action, s.observation) for s in trajectory.steps),
        score=trajectory.final_score,
    )  # fmt: skip


def actions_of(texts: list[str]) -> list[str]:
    """The actions of a conversation's assistant turns (the inverse of rendering)."""
    return [t.removeprefix(ACTION_PREFIX) for t in texts if t.startswith(ACTION_PREFIX)]


def fastchat_item(episode: ChatEpisode) -> dict[str, Any]:
    texts = episode.texts()
    texts[0] = f"{INSTRUCTIONS}\n\n{texts[0]}"
    turns = [{"from": "gpt" if i % 2 else "human", "value": t} for i, t in enumerate(texts)]
    return {"id": episode.item_id, **episode.metadata(), "conversations": turns}


def agenttraj_item(episode: ChatEpisode) -> dict[str, Any]:
    opening = [
        {"from": "human", "loss": None, "value": INSTRUCTIONS},
        {"from": "gpt", "loss": False, "value": ACKNOWLEDGEMENT},
    ]
    turns = [
        {"from": "gpt", "loss": True, "value": t} if i % 2 else
        {"from": "human", "loss": None, "value": t}
        for i, t in enumerate(episode.texts())
    ]  # fmt: skip
    return {"item_id": episode.item_id, **episode.metadata(), "conversations": opening + turns}


def openai_item(episode: ChatEpisode) -> dict[str, Any]:
    messages = [{"role": "system", "content": INSTRUCTIONS}]
    messages += [
        {"role": "assistant" if i % 2 else "user", "content": t}
        for i, t in enumerate(episode.texts())
    ]
    return {**episode.metadata(), "messages": messages}


RENDERERS: dict[ChatFormat, Callable[[ChatEpisode], dict[str, Any]]] = {
    ChatFormat.fastchat: fastchat_item,
    ChatFormat.agenttraj: agenttraj_item,
    ChatFormat.openai: openai_item,
}


def item_actions(item: dict[str, Any]) -> list[str]:
    """The actions of an exported item of any format, in order."""
    if "messages" in item:
        texts = [m["content"] for m in item["messages"] if m["role"] == "assistant"]
    else:
        texts = [t["value"] for t in item["conversations"] if t["from"] == "gpt"]
    return actions_of(texts)
