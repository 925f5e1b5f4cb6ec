# @package _global_
# SwiftSage with different LLMs on the same episodes (each needs its provider's key):
#   python run.py +experiment=ablation_llm
defaults:
  - swiftsage_gpt4
  - override /hydra/launcher: joblib

hydra:
  mode: MULTIRUN
  sweeper:
    params:
      llm: gpt4,gpt35,gpt4o,claude
  launcher:
    n_jobs: 1
