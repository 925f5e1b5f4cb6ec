# Uniform over the valid actions: the floor.
defaults:
  - /schemas/agent/schema@_here_
  - _self_

name: random
paper_row: null
uses_swift: false
uses_llm: false
build:
  _target_: swiftsage.agents.random_agent.RandomAgent
  _partial_: true
