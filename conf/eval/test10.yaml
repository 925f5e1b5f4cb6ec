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
batch_swift: null          # wait for all running episodes' steps: one Swift pass for all;
                           # false: one pass for the steps that came back; null: wait on a
                           # GPU only (on a CPU, overlapping Swift with the simulators wins)
swift_candidates: 5
shard: null                # I/N: this process plays every N-th episode from the I-th
                           # (0-based) into its own records file of the same run folder
