# ReAct's prompt, version 1 (paper §2.3, §4.2): one or two whole train-split oracle runs of
# the task type with subgoal thoughts derived from them (see `subgoals` below and
# src/swiftsage/baselines/subgoals.py), then the episode so far; one action or one thought
# per call (agent=react). reflexion_paper extends this option with `reflect`.
# Templates are Jinja2 (trim_blocks, lstrip_blocks, strict undefined). Bump `version` when
# the wording changes.
defaults:
  - /schemas/prompt/react_schema@_here_
  - _self_

name: react_paper
version: 1

think_prefix: "think:"
think_observation: "OK."
answer_tokens: 100

history:
  max_steps: 20
  observation_chars: 200

demos:
  count: 2
  max_steps: 60
  observation_chars: 200
  skip_prefixes: ["open door", "close door"]   # doors are open in the evaluation setting

# Subgoal thoughts of the demonstrations: a trajectory is cut at each rewarded action that
# is not a movement; that action, in words, is the subgoal of the segment it ends.
subgoals:
  movement_prefixes: ["teleport to", "go to", "open door", "close door"]
  argument_suffixes: [" in inventory"]
  phrases:
    - {form: "teleport to {0}", phrase: "go to the {0}"}
    - {form: "go to {0}", phrase: "go to the {0}"}
    - {form: "focus on {0}", phrase: "focus on the {0}"}
    - {form: "pick up {0}", phrase: "pick up the {0}"}
    - {form: "move {0} to {1}", phrase: "put the {0} in the {1}"}
    - {form: "pour {0} into {1}", phrase: "pour the {0} into the {1}"}
    - {form: "dunk {0} into {1}", phrase: "dunk the {0} into the {1}"}
    - {form: "use {0} on {1}", phrase: "use the {0} on the {1}"}
    - {form: "connect {0} to {1}", phrase: "connect the {0} to the {1}"}
    - {form: "activate {0}", phrase: "turn on the {0}"}
    - {form: "deactivate {0}", phrase: "turn off the {0}"}
    - {form: "open {0}", phrase: "open the {0}"}
    - {form: "close {0}", phrase: "close the {0}"}
    - {form: "mix {0}", phrase: "mix what the {0} holds"}
    - {form: "look at {0}", phrase: "look at the {0}"}
    - {form: "examine {0}", phrase: "examine the {0}"}
    - {form: "read {0}", phrase: "read the {0}"}
    - {form: "eat {0}", phrase: "eat the {0}"}
    - {form: "wait1", phrase: "wait for a moment"}
    - {form: "wait", phrase: "wait for a while"}
  fallback: 'do "{action}"'
  room: " in the {room}"
  plan: >-
    To solve the task I need to:
    {% for s in subgoals %}({{ loop.index }}) {{ s }}{{ "." if loop.last else ";" }} {% endfor %}
  next: "Step {{ number - 1 }} of {{ total }} is done ({{ previous }}). Next I need to {{ subgoal }}."

system: |-
  You are an agent that solves science tasks in ScienceWorld, a text-based simulation of a
  house and its surroundings. You act by typing one action at a time, and you may think
  before acting. You answer in exactly the format asked for.

act: |-
  Solve the task by interacting with the environment one action at a time. Besides the environment's actions you may think: a line "{{ think_prefix }} <your thought>" plans the next subgoals or checks your progress, and the environment answers it only with "{{ think_observation }}".
  {% for d in demos %}

  An example: a successful run on another variation of this task type. Each "> " line is an action or a thought, followed by what the environment answered.
  Task: {{ d.task }}
  {% for t in d.turns %}
  {% if t.thought %}
  > {{ think_prefix }} {{ t.thought }}
  {{ think_observation }}
  {% else %}
  > {{ t.action }}
  {{ t.observation }}
  {% endif %}
  {% endfor %}
  {% if d.truncated %}
  (the example is cut here)
  {% endif %}
  {% endfor %}
  {% if reflections %}

  You tried this task before and failed. Your reflections on those attempts:
  {% for r in reflections %}
  Attempt {{ loop.index }}: {{ r }}
  {% endfor %}
  {% endif %}

  Your task: {{ task }}
  {% if history %}
  Your run so far ({{ step }} actions; the most recent turns, oldest first):
  {% for t in history %}
  {% if t.thought %}
  > {{ think_prefix }} {{ t.thought }}
  {{ think_observation }}
  {% else %}
  > {{ t.action }}
  {{ t.observation }}
  {% endif %}
  {% endfor %}
  {% else %}
  You have not acted yet.
  {% endif %}

  Score so far: {{ score }} of 100.
  Where you are now:
  {{ look }}
  {{ inventory }}

  Write your next line only: one ScienceWorld action (such as "teleport to kitchen" or "pick up thermometer"), or a thought starting with "{{ think_prefix }}".
