# @package _global_
# The gold path on the paper's 270 test episodes: the upper bound and a harness check.
defaults:
  - override /recipe: evaluate
  - override /agent: oracle
  - override /eval: test10
