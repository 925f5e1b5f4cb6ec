# Model selection on the dev split: the first 5 dev variations per task.
defaults:
  - test10
  - _self_

name: dev
split: dev
variations_per_task: 5
