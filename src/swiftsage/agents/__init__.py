"""Agents: policies that decide one action at a time inside the evaluator's loop."""

from swiftsage.agents.base import Agent, Decision, EpisodeInfo

__all__ = ["Agent", "Decision", "EpisodeInfo"]
