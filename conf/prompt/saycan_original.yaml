# SayCan's prompt with the released structure, version 1 (docs/released-code.md#f2,
# baselines/eval_agent_saycan.py): one user message, a transcript that grows by one turn per
# step: a framing line, one train-split example of the task type (start look, task, each
# "> action" with its observation), the task section (start look, task), the episode's turns,
# and a final ">" the LLM continues. No think lines (the released prompt_no_think). Wording is
# ours. Bump `version` when the wording changes.
defaults:
  - saycan_schema
  - _self_

name: saycan_original
version: 1

candidates: 5                   # unused by this template: each sample is one action
answer_tokens: 50

history:
  max_steps: null               # every turn (the length control cuts the oldest)
  condense: false               # observations whole, newlines and tabs as spaces (`clean`)

demos:
  count: 1                      # the released one-shot example
  max_steps: null
  condense: false
  skip_prefixes: []

call:                           # llm_gpt (saycan:29-42)
  samples: 5
  temperatures: [0.5]
  min_chars: 0
  max_tokens: 50
  stop: ["\n"]
  top_p: 1.0

length:                         # saycan:118-144: the example's turns first, then the episode's
  context_tokens: ${llm.context_tokens}   # gpt4: 8192, gpt35: 4096 (null: 4097)
  reserve_tokens: 60
  tokenizer: cl100k_base

system: ""                      # one user message, no system message

act: |-
  Solve a task in a household by typing one action per line. First, an example of a solved task.
  {% for d in demos %}
  {{ d.start }}
  {{ d.task }}
  {% for t in d.turns %}
  > {{ t.action }}
  {{ t.observation }}
  {% endfor %}
  {% endfor %}

  Now your task.
  {{ start }}
  {{ task }}
  {% for t in history %}
  > {{ t.action }}
  {{ t.observation }}
  {% endfor %}
  >
