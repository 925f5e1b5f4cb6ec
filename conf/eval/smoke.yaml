# A quick look: two short tasks, two test variations each, 30 steps.
defaults:
  - test10
  - _self_

name: smoke
tasks: ["4-2", "7-1"]
variations_per_task: 2
step_limit: 30
source: "a quick look at two short tasks (not a published protocol)"
notes: >-
  An episode ends when the task is done, at a fatal −100, or at the step limit.
