# SwiftSage (paper §3.4): Swift acts, Sage (llm/, prompt/) takes over by the switch/ rules.
# switch=paper runs the paper's description; switch=original the released code's loop, with
# the stop rules below and the fallback_ranker part (docs/switch.md#released).
defaults:
  - swiftsage_schema
  - _self_

name: swiftsage
paper_row: swiftsage_gpt4
uses_swift: true
uses_llm: true
validity: ${switch.validity}   # listed | accepted; set: overrides the switch's
parts: [sage, fallback_ranker]   # fallback_ranker: built only for switch=original
stop:                     # the released loop's caps (switch=original; docs/released-code.md#b14, A2.4)
  min_entries: 100        # stop once this many rewards (the placeholder counts; null: never) …
  zero_reward_window: 30  # … end with this many zero rewards
  max_steps: 600          # recorded steps (2 × the released 300-move limit)
  max_idle_iterations: 10 # ours: iterations in a row that send nothing to the simulator
build:
  _target_: swiftsage.agents.swiftsage.build_swiftsage
  _partial_: true
  switch: ${switch}
  validity: ${agent.validity}
  stop: ${agent.stop}
