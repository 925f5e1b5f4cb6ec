# @package _global_
# Reflexion with GPT-4 (paper Table 1, 45.34 overall) on the 270 test episodes: prepare (the oracle
# trajectories its demonstrations come from) → evaluate. Needs OPENAI_API_KEY.
defaults:
  - override /recipe: pipeline
  - override /agent: reflexion
  - override /agent/rules: reflexion_original   # the released code's rules (agent/rules=reflexion_paper: the paper's)
  - override /llm: gpt4
  - override /data: paper
  - override /eval: test10
