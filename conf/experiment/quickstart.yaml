# @package _global_
# The whole loop on a laptop, offline, no key: prepare data=tiny, train t5_tiny on the CPU
# for about a minute, then evaluate the oracle, Swift-only and SwiftSage (with the tiny
# offline SmolLM2) on short test variations, one job each (conf/quickstart/), and print
# the results side by side. Rerunning it reuses every artifact and finished episode.
defaults:
  - override /recipe: pipeline
  - override /data: tiny
  - override /model: t5_tiny
  - override /trainer: cpu
  - override /logger: csv
  - override /eval: smoke

trainer:
  # The dev loss is lowest at the second validation (step 109: 88 train examples, 6 steps an
  # epoch, a validation every 100 batches); later steps only overfit, so 300 steps exported
  # that same checkpoint. 120 ends just after it (docs/quickstart.md).
  max_steps: 120

hydra:
  mode: MULTIRUN
  sweeper:
    params:
      +quickstart: oracle,swift_only,swiftsage
