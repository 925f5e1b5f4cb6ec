# A provider of our own (examples/llm/canned.py), served in-process: litellm sends every
# model named canned/<anything> to it. No key, no network.
defaults:
  - schema
  - _self_

name: canned
model: canned/table-v1
custom_provider:
  _target_: examples.llm.canned.CannedAnswers
  answers:
    "Q1": "Q1: a thermometer. Q4: pick up the thermometer, then focus on the substance."
  default: "Action 1: TELEPORT(kitchen) --> You teleport to the kitchen."
