# Swift alone (paper Table 3): its best valid candidate each step, no immediate repeats.
name: swift_only
paper_row: swift_only
uses_swift: true
uses_llm: false
build:
  _target_: swiftsage.agents.swift_only.SwiftOnlyAgent
  _partial_: true
  avoid_repeats: true
