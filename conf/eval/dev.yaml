# Model selection on the dev split: the first 5 dev variations per task.
defaults:
  - test10
  - _self_

name: dev
split: dev
variations_per_task: 5
source: "model selection on ScienceWorld's dev split (not a published protocol)"
notes: >-
  An episode ends when the task is done, at a fatal −100, or at the step limit.
