# ReAct (paper §2.3, §4.2): one LLM call per step with `think:` subgoal thoughts. Its rules and
# prompt are a preset: agent/rules=react_paper (the default, prompt=react_paper: an action not
# valid verbatim goes to the nearest valid one) or react_original (the released code's, F3).
defaults:
  - react_schema
  - rules: react_paper
  - _self_

name: react
paper_row: react_gpt4
uses_swift: false
uses_llm: true
step_limit: ${agent.rules.step_limit}               # set: overrides eval.step_limit
resolve_ambiguity: ${agent.rules.resolve_ambiguity} # set: overrides env.resolve_ambiguity
validity: ${agent.rules.validity}   # listed | accepted; set: overrides the preset's
parts: [llm, prompt, demos]   # built once per run (swiftsage.agents.factory)
build:
  _target_: swiftsage.agents.react.ReActAgent
  _partial_: true
  fallback_action: ${agent.rules.fallback_action}   # when the answer holds no action
  max_thoughts: ${agent.rules.max_thoughts}         # thoughts in a row before an action
  think_turns_count: ${agent.rules.think_turns_count}
  max_turns: ${agent.rules.max_turns}
  grounding: ${agent.rules.grounding}
  loop_stop: ${agent.rules.loop_stop}
  placeholder: ${agent.rules.placeholder}
  validity: ${agent.validity}
