# The paper's protocol: the first 10 test variations of every task (270 episodes),
# ScienceWorld's `easy` simplification, one step limit for every agent.
defaults:
  - /schemas/eval/schema@_here_
  - _self_

name: test10
split: test                # train, dev or test
variations_per_task: 10    # the first N variations of the split per task (null: all)
# tasks: every task (the schema's default); e.g. eval.tasks=[4-2,7-1]
episodes: {}               # an explicit protocol: task id -> variations (replaces tasks and
                           # variations_per_task)
step_limit: 300            # the paper's SwiftSage setting (its baselines used 100)
step_limits: {}            # per task id, over step_limit
limit_moves: true          # the simulator's moves count too, as in the released code
                           # (`wait` costs 11); false: only agent actions count
simplifications: easy
go_to_as_teleport: true    # Swift learnt door-based `go to X`; teleport when that is valid
batch_swift: null          # wait for all running episodes' steps: one Swift pass for all;
                           # false: one pass for the steps that came back; null: wait on a
                           # GPU only (on a CPU, overlapping Swift with the simulators wins)
swift_candidates: 5
plot: true                 # trajectories.png beside results.md
# the protocol card at the top of results.md: where the protocol comes from, and what
# else a reader must know to compare (simplifications, how limits are counted)
source: "SwiftSage (Lin et al., 2023), section 4.1 and the released evaluation code"
notes: >-
  An episode ends when the task is done, at a fatal −100, or at the step limit. The gold
  paths of 1-2, 1-3 and 1-4 variations 24 and 25 (mercury) need 321 to 366 simulator
  moves, so with moves counted the oracle cannot finish them.
published: []             # other harnesses' scores on this protocol: {model, score, source}
scoring:
  episode: lenient         # the paper's: the last non-negative score (strict: 0 after −100)
  overall: all             # mean over all tasks; `positive`: tasks > 0 only (released, Q-27)
metrics:                   # the bootstrap behind every confidence interval
  samples: 1000
  confidence: 0.95
  seed: 0
shard: null                # I/N: this process plays every N-th episode from the I-th
                           # (0-based) into its own records file of the same run folder
