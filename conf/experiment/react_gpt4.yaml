# @package _global_
# ReAct with GPT-4 (paper Table 1, 36.43 overall) on the 270 test episodes: prepare (the oracle
# trajectories its demonstrations come from) → evaluate. Needs OPENAI_API_KEY.
defaults:
  - override /recipe: pipeline
  - override /agent: react
  - override /agent/rules: react_original   # the released code's rules (agent/rules=react_paper: the paper's)
  - override /llm: gpt4
  - override /data: paper
  - override /eval: test10
