# A few short tasks and variations: for the quickstart and the tests (about a minute).
defaults:
  - paper
  - _self_

name: tiny
tasks: ["4-2", "7-1", "6-2"]
splits:
  train: 4
  dev: 2
