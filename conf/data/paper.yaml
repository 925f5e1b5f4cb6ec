# The paper's Swift imitation data (appendix A, Table 2): gold paths of all train
# variations and the first 10 dev variations per task, collected without
# simplifications, down-sampled, formatted as K=10 "v4" windows.
defaults:
  - /schemas/data/schema@_here_
  - _self_

name: paper
# tasks: every task (the schema's default); e.g. data.tasks=[4-2,7-1]
splits:         # split -> at most this many variations per task (null: all of them)
  train: null   # all train variations left after the variation caps
  dev: 10       # the first 10 dev variations of each task
variation_order: first   # which ones a split's limit keeps: first (lowest ids) or spread
                         # (evenly spaced: 6-2's first 12 train variations are all green)
simplifications: ""         # the gold paths are collected without simplifications
collect_step_limit: 10000   # moves a gold replay may take
max_attempts: 3             # replays of a variation whose JVM died
k: 10                       # Swift's history window: the last K actions
format: v4                  # v4: the released checkpoint's input format; readable
downsample:
  seed: 1
  variation_caps: {"3-3": 100, "9-1": 50, "9-2": 50, "9-3": 50, "10-1": 50, "10-2": 50}
  drop_actions: ["look around"]
  drop_action_prefixes: ["close door"]
  min_steps: 2
