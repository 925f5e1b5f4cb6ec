# @package _global_
# The whole loop on a laptop, offline, no key: prepare data=tiny, train t5_tiny on the CPU
# for a few minutes, then evaluate the oracle, Swift-only and SwiftSage (with the tiny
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
  max_steps: 300

hydra:
  mode: MULTIRUN
  sweeper:
    params:
      +quickstart: oracle,swift_only,swiftsage
