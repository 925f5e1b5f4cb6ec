# ReAct, the paper's rules (§2.3, §4.2) with its prompt (prompt=react_paper): at most 2
# thoughts in a row, edit-distance grounding; eval.step_limit. These are the defaults of
# ReActRulesConfig (src/swiftsage/baselines/config.py).
defaults:
  - /schemas/agent/rules/react_schema@_here_
  - override /prompt@_global_.prompt: react_paper
  - _self_

name: react_paper
