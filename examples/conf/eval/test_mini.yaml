# The released baselines' episode set (test_mini): each task's first 3 test variations, a
# 100-step limit counting the simulator's moves, the `easy` simplification.
defaults:
  - test10
  - _self_

name: test_mini
variations_per_task: 3
step_limit: 100
source: "the released SwiftSage baselines' `--set test_mini` (run_eval_*.sh)"
notes: >-
  The released code ran its baselines on these 90 episodes; the paper's tables report
  the first 10 test variations (eval=test10).
