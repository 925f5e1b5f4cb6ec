# SwiftSage (paper §3.4): Swift acts, Sage (llm/, prompt/) takes over by the switch/ rules.
name: swiftsage
paper_row: swiftsage_gpt4
uses_swift: true
uses_llm: true
build:
  _target_: swiftsage.agents.swiftsage.SwiftSageAgent
  _partial_: true
  switch: ${switch}
