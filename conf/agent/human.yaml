# A person at the terminal (`recipe=play`); recorded like any agent's episodes.
defaults:
  - /schemas/agent/schema@_here_
  - _self_

name: human
paper_row: null
uses_swift: false
uses_llm: false
build:
  _target_: swiftsage.evaluate.play.refuse_evaluate
  _partial_: true
