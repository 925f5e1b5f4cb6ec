# Swift alone (paper Table 3). Its rules are a preset: agent/rules=swift_only_paper (the
# default: its best valid candidate each step, no immediate repeats) or swift_only_original
# (the released code's, docs/released-code.md#f1).
defaults:
  - swift_only_schema
  - rules: swift_only_paper
  - _self_

name: swift_only
paper_row: swift_only
uses_swift: true
uses_llm: false
step_limit: ${agent.rules.step_limit}               # set: overrides eval.step_limit
resolve_ambiguity: ${agent.rules.resolve_ambiguity} # set: overrides env.resolve_ambiguity
validity: ${agent.rules.validity}   # listed | accepted; set: overrides the preset's
build:
  _target_: swiftsage.agents.swift_only.SwiftOnlyAgent
  _partial_: true
  avoid_repeats: ${agent.rules.avoid_repeats}
  grounding: ${agent.rules.grounding}
  loop_stop: ${agent.rules.loop_stop}
  placeholder: ${agent.rules.placeholder}
  validity: ${agent.validity}
  fallback_action: ${agent.rules.fallback_action}
