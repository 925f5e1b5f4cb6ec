# @package _global_
# Swift alone (paper Table 3, 49.22 overall): prepare → train flan-t5-large → evaluate.
# An ablation over the window size:  python run.py -m +experiment=swift_only data.k=1,5,10
defaults:
  - override /recipe: pipeline
  - override /agent: swift_only
  - override /agent/rules: swift_only_original   # the released rules (swift_only_paper: the paper's)
  - override /data: paper
  - override /model: flan_t5_large
  - override /trainer: gpu
  - override /eval: test10
