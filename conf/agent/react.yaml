# ReAct (paper §2.3, §4.2): one LLM call per step with `think:` subgoal thoughts
# (prompt=react_paper); an action not valid verbatim goes to the nearest valid one.
defaults:
  - override /prompt@_global_.prompt: react_paper
  - _self_

name: react
paper_row: react_gpt4
uses_swift: false
uses_llm: true
parts: [llm, prompt, demos]   # built once per run (swiftsage.agents.factory)
build:
  _target_: swiftsage.agents.react.ReActAgent
  _partial_: true
  fallback_action: look around    # when the answer holds no action
  max_thoughts: 2                 # thoughts in a row before an action is required
