# Every test variation of every task (ScienceWorld's whole test split), otherwise test10.
defaults:
  - test10
  - _self_

name: test_all
variations_per_task: null
source: "ScienceWorld's test split (Wang et al., 2022), every variation"
