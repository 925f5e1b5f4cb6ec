# Swift alone, the paper's rules (paper Table 3): its best valid candidate each step, never
# the action just taken; eval.step_limit applies. See swift_only_original for the released ones.
defaults:
  - swift_only_schema
  - _self_

name: swift_only_paper
avoid_repeats: true
