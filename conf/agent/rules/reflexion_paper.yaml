# Reflexion, the paper's rules (§2.3, §4.2; Table 1: "up to four rounds") with its prompt
# (prompt=reflexion_paper): ReAct's paper rules in each trial, a trial of 100 ends the
# variation, every reflection shown. These are the defaults of ReflexionRulesConfig
# (src/swiftsage/baselines/config.py).
defaults:
  - reflexion_schema
  - override /prompt@_global_.prompt: reflexion_paper
  - _self_

name: reflexion_paper
