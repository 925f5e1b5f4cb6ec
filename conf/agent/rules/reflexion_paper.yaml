# Reflexion, the paper's rules (§2.3, §4.2; Table 1: "up to four rounds") with its prompt
# (prompt=reflexion_paper): ReAct's paper rules in each trial, a trial of 100 ends the
# variation, every reflection shown. These are the defaults of ReflexionRulesConfig
# (src/swiftsage/baselines/config.py).
defaults:
  - /schemas/agent/rules/reflexion_schema@_here_
  - override /prompt@_global_.prompt: reflexion_paper
  - _self_

name: reflexion_paper
