# Reflexion's prompts with the released structure, version 1 (docs/released-code.md#f4,
# baselines/eval_agent_reflexion.py, reflexion_baseline/reflexion_utils.py): react_original's
# transcript with the memory block (the last reflections, Trial 0…) between the example and
# the task, the retry ladder (temperatures 0, 0.2, … 1.0 until an answer has 5 characters),
# and `reflect`: the instruction, the trial's transcript from its start look with a failure
# line, the earlier plans (Trial #i) and a "New plan:" cue. The released reflect prompt also
# held two ALFWorld household examples [Q-33]; they are not reproduced (docs/released-code.md#f4). Wording
# is ours. Bump `version` when the wording changes.
defaults:
  - react_original
  - _self_

name: reflexion_original
version: 1

call:                           # llm_gpt (reflexion:28-47): the retry ladder
  samples: 1
  temperatures: [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]
  min_chars: 5
  max_tokens: 50
  stop: ["\n"]
  top_p: 1.0

reflection_call:                # get_completion (reflexion_utils.py:60-80)
  samples: 1
  temperatures: [0.0]
  min_chars: 0
  max_tokens: 256
  stop: []
  top_p: 1.0
reflection_chars: null          # the reflection is kept whole

length:
  context_tokens: ${llm.context_tokens}   # gpt4: 8192, gpt35: 4096 (null: 4097)
  reserve_tokens: 60
  reflection_reserve_tokens: 266
  tokenizer: cl100k_base

reflect: |-
  This is the record of a task you attempted and failed. Leave the description of the environment aside and look at the course you took: which steps were missing or wrong? Write a brief new plan that corrects this and names the concrete actions the task needs that you did not take; you will follow it on your next attempt. Begin the plan with "Plan".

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
  Outcome: failed.
  {% if reflections %}

  Your plans after the earlier attempts:
  {% for r in reflections %}
  Trial #{{ loop.index0 }}: {{ r }}
  {% endfor %}
  {% endif %}

  New plan:
