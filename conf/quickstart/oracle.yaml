# @package _global_
# quickstart job: the oracle on the quickstart's short test variations
defaults:
  - override /agent: oracle

eval:
  tasks: ["4-2", "7-1", "6-2"]
