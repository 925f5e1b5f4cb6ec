# @package _global_
# The whole loop on a laptop, offline, no key: prepare data=tiny, train t5_tiny on the CPU
# for a few minutes, then evaluate the oracle, Swift-only and SwiftSage (with the tiny
# offline SmolLM2) on a few short test variations, printing the results side by side.
defaults:
  - override /recipe: pipeline
  - override /data: tiny
  - override /model: t5_tiny
  - override /trainer: cpu
  - override /logger: csv
  - override /llm: smollm2_local
  - override /eval: smoke

trainer:
  max_steps: 300
eval:
  tasks: ["4-2", "7-1", "6-2"]

hydra:
  mode: MULTIRUN
  sweeper:
    params:
      agent: oracle,swift_only,swiftsage
