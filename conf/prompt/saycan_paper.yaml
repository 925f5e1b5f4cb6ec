# SayCan's prompt, version 1 (paper §2.3, §4.2): whole train-split oracle runs of the task
# type as examples, the recent history and the current state; the LLM answers with its top
# `candidates` next actions, which SentenceBERT then maps onto the valid ones (agent=saycan).
# Templates are Jinja2 (trim_blocks, lstrip_blocks, strict undefined). Bump `version` when
# the wording changes.
defaults:
  - /schemas/prompt/saycan_schema@_here_
  - _self_

name: saycan_paper
version: 1

candidates: 5
answer_tokens: 120

history:
  max_steps: 20
  observation_chars: 200

demos:
  count: 2
  max_steps: 60
  observation_chars: 200
  skip_prefixes: ["open door", "close door"]   # doors are open in the evaluation setting

system: |-
  You are an agent that solves science tasks in ScienceWorld, a text-based simulation of a
  house and its surroundings. You act by typing one action at a time, and you answer in
  exactly the format asked for.

act: |-
  {% for d in demos %}
  An example: a successful run on another variation of this task type. Each "> " line is an action, followed by what the environment answered.
  Task: {{ d.task }}
  {% for t in d.turns %}
  > {{ t.action }}
  {{ t.observation }}
  {% endfor %}
  {% if d.truncated %}
  (the example is cut here)
  {% endif %}

  {% endfor %}
  Your task: {{ task }}

  {% if history %}
  Your most recent actions ({{ history|length }} of the {{ step }} so far, oldest first) and what the environment answered:
  {% for t in history %}
  > {{ t.action }}
  {{ t.observation }}
  {% endfor %}
  {% else %}
  You have not acted yet.
  {% endif %}

  Score so far: {{ score }} of 100.
  Where you are now:
  {{ look }}
  {{ inventory }}

  Which {{ candidates }} actions are the best to take next? Write them as ScienceWorld actions (such as "teleport to kitchen", "pick up thermometer", "move metal pot to stove", "focus on red apple"), one per line, best first, numbered, and nothing else:
  1. <the best action>
  2. <the next best action>
