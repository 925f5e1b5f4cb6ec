# @package _global_
# quickstart job: SwiftSage with the offline SmolLM2 on two short episodes. The tiny Swift
# asks for help at almost every step and each Sage call takes the CPU some seconds, so the
# episode is kept short; a real run uses the experiments (docs/agents.md#experiments).
defaults:
  - override /agent: swiftsage
  - override /llm: smollm2_local

eval:
  tasks: ["4-2", "7-1"]
  variations_per_task: 1
  step_limit: 10
llm:
  # SmolLM2-135M writes until the limit (every answer of the quickstart hits it), so the
  # limit sets the job's time: 64 tokens hold a plan's first sentences and 3-4 grounded
  # actions, and halve the job's Sage time against 128 (docs/quickstart.md)
  max_tokens: 64
