# Reflexion's prompt, version 1 (paper §2.3, §4.2): react_paper, whose step prompt shows the
# reflections of the earlier failed trials, plus `reflect`, the prompt that writes one after
# a failed trial (agent=reflexion). Bump `version` when the wording changes.
defaults:
  - react_paper
  - _self_

name: reflexion_paper
version: 1

reflection_answer_tokens: 256
reflection_chars: 800

reflect: |-
  You attempted the task below and did not complete it: your score was {{ score }} of 100 after {{ step }} actions (attempt {{ trial }}).
  Task: {{ task }}
  {% if reflections %}

  Your reflections on your earlier attempts:
  {% for r in reflections %}
  Attempt {{ loop.index }}: {{ r }}
  {% endfor %}
  {% endif %}

  The last turns of this attempt ({{ history|length }}, oldest first):
  {% for t in history %}
  {% if t.thought %}
  > {{ think_prefix }} {{ t.thought }}
  {{ think_observation }}
  {% else %}
  > {{ t.action }}
  {{ t.observation }}
  {% endif %}
  {% endfor %}

  In a few sentences, say what went wrong and what you will do differently in your next attempt: name the actions and objects involved, and the order of the subgoals that will complete the task. Write the reflection only.
