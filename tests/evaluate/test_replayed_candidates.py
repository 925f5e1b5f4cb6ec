"""A replay hands the wrapped agent the recorded candidates, and the probabilities the agent
kept with its decision (``candidate_probabilities``) when it rested on them."""

from types import SimpleNamespace

from swiftsage.agents.base import Decision
from swiftsage.evaluate.reproduce.verify import RecordedSwift
from swiftsage.swift.candidates import Candidates


class Noting:
    """An agent that asks for Swift every step and notes the candidates it is given."""

    def __init__(self) -> None:
        self.given: list[Candidates | None] = []

    def reset(self, episode, view) -> None: ...

    def observe(self, view) -> str:
        return "a context"

    def act(self, view, candidates) -> Decision:
        self.given.append(candidates)
        return Decision("look around", "swift")


def test_the_replay_gives_back_the_probabilities_a_decision_rested_on():
    steps = [
        SimpleNamespace(candidates=("focus on bowl", "look around"),
                        info={"candidate_probabilities": [0.93, 0.02]}),
        SimpleNamespace(candidates=("look around",), info={}),
    ]  # fmt: skip
    agent = Noting()
    replay = RecordedSwift(agent, {("4-2", 7): SimpleNamespace(steps=steps)})
    replay.reset(SimpleNamespace(task=SimpleNamespace(task_id="4-2"), variation=7), None)
    for _ in range(3):  # the third step is past the recorded ones
        replay.observe(None)
        replay.act(None, None)
    first, second, past = agent.given
    assert first == ("focus on bowl", "look around") and first.probabilities == (0.93, 0.02)
    assert first.probability("focus on bowl") == 0.93
    assert second == ("look around",) and second.probabilities == ()
    assert second.probability("look around") is None
    assert past == () and isinstance(past, Candidates)
