# The simulator's gold path: the upper bound, and a check of the harness (scores 100).
defaults:
  - /schemas/agent/schema@_here_
  - _self_

name: oracle
paper_row: null
uses_swift: false
uses_llm: false
build:
  _target_: swiftsage.agents.oracle.OracleAgent
  _partial_: true
