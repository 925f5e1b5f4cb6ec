# ReAct's prompt with the released structure, version 1 (docs/released-code.md#f3,
# baselines/eval_agent_react.py): saycan_original's transcript, with think lines: the example
# has a plan thought first and a thought before each later subgoal (our subgoals, see
# `subgoals`), each answered by "OK."; the LLM's own thoughts enter the transcript the same
# way. One stripped line per call at temperature 0. Wording is ours. Bump `version` when the
# wording changes. reflexion_original extends this option.
defaults:
  - react_paper
  - _self_

name: react_original
version: 1

answer_tokens: 50

history:
  max_steps: null
  condense: false

demos:
  count: 1
  max_steps: null
  condense: false
  skip_prefixes: []

call:                           # llm_gpt (react:27-39)
  samples: 1
  temperatures: [0.0]
  min_chars: 0
  max_tokens: 50
  stop: ["\n"]
  top_p: 1.0

length:                         # react:124-140
  context_tokens: ${llm.context_tokens}   # gpt4: 8192, gpt35: 4096 (null: 4097)
  reserve_tokens: 60
  tokenizer: cl100k_base

system: ""

act: |-
  Solve a task in a household by typing one action per line; a line "{{ think_prefix }} ..." is a thought, which the environment answers with "{{ think_observation }}". First, an example of a solved task.
  {% for d in demos %}
  {{ d.start }}
  {{ d.task }}
  {% for t in d.turns %}
  {% if t.thought %}
  > {{ think_prefix }} {{ t.thought }}
  {{ think_observation }}
  {% else %}
  > {{ t.action }}
  {{ t.observation }}
  {% endif %}
  {% endfor %}
  {% endfor %}
  {% if reflections %}

  What you learnt from your earlier attempts at the task below:
  {% for r in reflections %}
  Trial {{ loop.index0 }}:
  {{ r }}
  {% endfor %}
  {% endif %}

  Now your task.
  {{ start }}
  {{ task }}
  {% for t in history %}
  {% if t.thought %}
  > {{ think_prefix }} {{ t.thought }}
  {{ think_observation }}
  {% else %}
  > {{ t.action }}
  {{ t.observation }}
  {% endif %}
  {% endfor %}
  >
