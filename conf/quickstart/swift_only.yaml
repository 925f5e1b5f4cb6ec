# @package _global_
# quickstart job: the tiny Swift alone
defaults:
  - override /agent: swift_only

eval:
  tasks: ["4-2", "7-1", "6-2"]
