# Swift alone, the paper's rules (paper Table 3): its best valid candidate each step, never
# the action just taken; eval.step_limit applies. These are the defaults of
# SwiftOnlyRulesConfig (src/swiftsage/baselines/config.py); swift_only_original has the
# released ones.
defaults:
  - /schemas/agent/rules/swift_only_schema@_here_
  - _self_

name: swift_only_paper
