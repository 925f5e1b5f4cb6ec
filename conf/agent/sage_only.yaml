# Sage alone (an ablation, no published row): Sage plans and grounds an action buffer each
# time the buffer is empty; no Swift. Buffer failures end a buffer by the switch/ rules.
defaults:
  - sage_only_schema
  - _self_

name: sage_only
paper_row: null
uses_swift: false
uses_llm: true
validity: ${switch.validity}   # listed | accepted; set: overrides the switch's
parts: [sage]   # built once per run (swiftsage.agents.factory)
build:
  _target_: swiftsage.agents.sage_only.SageOnlyAgent
  _partial_: true
  switch: ${switch}
  validity: ${agent.validity}
  fallback_action: look around    # when Sage gives nothing usable
