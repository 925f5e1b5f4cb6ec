# The paper's Swift imitation data (appendix A, Table 2): gold paths of all train
# variations and the first 10 dev variations per task, collected without
# simplifications, down-sampled, formatted as K=10 "v4" windows.
defaults:
  - schema
  - _self_

name: paper
splits:
  train: null   # all train variations left after the variation caps
  dev: 10       # the first 10 dev variations of each task
simplifications: ""
k: 10
format: v4
downsample:
  seed: 1
  variation_caps: {"3-3": 100, "9-1": 50, "9-2": 50, "9-3": 50, "10-1": 50, "10-2": 50}
  drop_actions: ["look around"]
  drop_action_prefixes: ["close door"]
  min_steps: 2
