"""The prompting baselines' parts (paper §4.2): prompts, demonstrations with subgoal
thoughts, answer parsing, edit-distance grounding and SayCan's SentenceBERT reranker.

The agents themselves live in :mod:`swiftsage.agents` (``saycan``, ``react``,
``reflexion``); sentence-transformers is imported only when a reranker is built.
"""
