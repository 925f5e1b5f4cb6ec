# Reflexion, the paper's rules (§2.3, §4.2; Table 1: "up to four rounds") with its prompt
# (prompt=reflexion_paper): ReAct's paper rules in each trial, every reflection shown.
defaults:
  - reflexion_schema
  - override /prompt@_global_.prompt: reflexion_paper
  - _self_

name: reflexion_paper
max_thoughts: 2
max_trials: 4
success_score: 100
memory_size: null
