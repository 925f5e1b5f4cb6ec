# @package _global_
# SayCan with GPT-4 (paper Table 1, 33.82 overall) on the 270 test episodes: prepare (the oracle
# trajectories its demonstrations come from) → evaluate. Needs OPENAI_API_KEY.
defaults:
  - override /recipe: pipeline
  - override /agent: saycan
  - override /agent/rules: saycan_original   # the released code's rules (agent/rules=saycan_paper: the paper's)
  - override /llm: gpt4
  - override /data: paper
  - override /eval: test10
