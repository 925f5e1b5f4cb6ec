# The tutorial agent (examples/agents/keyword.py): the valid action sharing the most words
# with the task, never one of its last `memory` actions. No Swift, no LLM.
defaults:
  - schema
  - _self_

name: keyword
paper_row: null      # no published row to print beside it
uses_swift: false
uses_llm: false
build:
  _target_: examples.agents.keyword.KeywordAgent
  _partial_: true    # the evaluator builds one agent per episode
  memory: 3
  ignored: [your, task, is, to, the, a, of, on, in, it, and, first, focus]
