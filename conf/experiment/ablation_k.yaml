# @package _global_
# Swift-only over the history window K, one job per value, in parallel worker processes:
#   python run.py +experiment=ablation_k
# On a SLURM cluster: add hydra/launcher=submitit_slurm (and hydra.launcher.* settings).
# Sweep folders are named by the overrides, so a rerun resumes every job.
defaults:
  - swift_only
  - override /hydra/launcher: joblib

hydra:
  mode: MULTIRUN
  sweeper:
    params:
      data.k: 1,5,10
  launcher:
    n_jobs: 1   # each job already runs env.num_workers JVMs
