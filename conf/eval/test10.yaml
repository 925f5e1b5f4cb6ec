# The paper's protocol: the first 10 test variations of every task (270 episodes),
# ScienceWorld's `easy` simplification, one step limit for every agent.
defaults:
  - schema
  - _self_

name: test10
split: test
variations_per_task: 10
step_limit: 300            # the paper's SwiftSage setting (its baselines used 100)
simplifications: easy
go_to_as_teleport: true    # Swift learnt door-based `go to X`; teleport when that is valid
batch_swift: null          # one Swift pass for all running episodes; null: on a GPU only
                           # (on a CPU, overlapping Swift with the simulators is faster)
swift_candidates: 5
