# Sage's prompts, version 1: planning with the paper's five questions (§3.3) and memory
# augmentation (appendix B.2: objects seen in earlier rooms, history lines tagged with their
# location), grounding with formal action types (appendix B.2) into an action buffer.
# Templates are Jinja2 (trim_blocks, lstrip_blocks, strict undefined). Bump `version` when
# the wording changes: the golden-render tests pin the output of each version.
defaults:
  - /schemas/prompt/schema@_here_
  - _self_

name: sage_paper
version: 1
sage_class: swiftsage.sage.sage.Sage   # the Sage that builds these prompts

memory:
  plan_history: null        # the whole history, condensed (the paper)
  ground_history: 10        # "the recent action history of the past 10 time steps"
  observation_chars: 160
  failed_actions: 5
  failure_phrases: ["No known action matches that input", "can't", "cannot", "doesn't",
                    "does not", "not", "nothing happens", "unknown"]
  ignore_objects: ["the agent", "a substance called air"]

demos:
  count: 1
  max_actions: 30
  skip_prefixes: ["open door", "close door"]   # doors are open in the evaluation setting

# The formal action types (appendix B.2), in the order the grounding prompt lists them.
# forms: the ScienceWorld action for each number of arguments; reads: other phrasings.
action_types:
  - name: WAIT
    signature: WAIT()
    remark: let time pass, e.g. while something on the stove heats up
    forms: ["wait"]
    reads: ["wait1"]
  - name: TELEPORT
    signature: TELEPORT(room)
    remark: go directly to a room, e.g. TELEPORT(kitchen)
    forms: ["teleport to {0}"]
    aliases: [TELEPORT_TO, GOTO, GO_TO]
    reads: ["go to {0}"]
  - name: LOOK
    signature: LOOK(object)
    remark: see what an object is or what a container holds
    forms: ["look at {0}"]
    aliases: [LOOK_AT]
    reads: ["look in {0}"]
  - name: READ
    signature: READ(object)
    remark: read an object with writing on it, such as a recipe or a book
    forms: ["read {0}"]
  - name: PICK
    signature: PICK(object)
    remark: pick up an object and put it into your inventory
    forms: ["pick up {0}"]
    aliases: [PICK_UP, PICKUP, TAKE]
  - name: OPEN
    signature: OPEN(object)
    remark: open an object (a door, a freezer…) to search it or put things in it, e.g. OPEN(freezer)
    forms: ["open {0}"]
  - name: ACTIVATE
    signature: ACTIVATE(object)
    remark: turn on a device such as a sink or a stove, so that you can use it
    forms: ["activate {0}"]
    aliases: [TURN_ON]
  - name: DEACTIVATE
    signature: DEACTIVATE(object)
    remark: turn a device off
    forms: ["deactivate {0}"]
    aliases: [TURN_OFF]
  - name: EXAMINE
    signature: EXAMINE(object)
    remark: look at an object carefully, e.g. EXAMINE(light bulb); a room cannot be examined
    forms: ["examine {0}"]
  - name: CONNECT
    signature: CONNECT(object A, object B)
    remark: connect two objects of a circuit, e.g. a wire to a battery terminal
    forms: ["connect {0}", "connect {0} to {1}"]
  - name: MOVE
    signature: MOVE(object, place)
    remark: move or place an object into or onto a place
    forms: ["move {0} to {1}"]
    aliases: [PUT, PLACE]
  - name: USE
    signature: USE(object A, object B)
    remark: use object A on object B, e.g. USE(thermometer, water) to measure the water's temperature
    forms: ["use {0}", "use {0} on {1}"]
  - name: MIX
    signature: MIX(container)
    remark: mix what a container holds, e.g. MIX(cup)
    forms: ["mix {0}"]
  - name: DUNK
    signature: DUNK(object A, object B)
    remark: dunk object A into liquid B
    forms: ["dunk {0} into {1}"]
    reads: ["dunk {0} in {1}"]
  - name: DROP
    signature: DROP(object A, object B)
    remark: drop object A (into object B, when given)
    forms: ["drop {0}", "move {0} to {1}"]
    reads: ["put down {0}"]
  - name: POUR
    signature: POUR(object A, object B)
    remark: pour object A into container B, e.g. POUR(red paint, wood cup)
    forms: ["pour {0} into {1}"]
    reads: ["pour {0} in {1}"]
  - name: FOCUS
    signature: FOCUS(object)
    remark: focus on an object the task asks for (a substance, a plant, an animal…); a wrong focus can end the task
    forms: ["focus on {0}"]
    aliases: [FOCUS_ON]

system: |-
  You are the slow, deliberate planner of an agent that solves science tasks in
  ScienceWorld, a text-based simulation of a house and its surroundings. Reason
  carefully and answer concisely, in the format asked for.

plan: |-
  Task: {{ task }}

  Action history ({{ history|length }} of the {{ step }} actions so far, oldest first; each line says where it was taken):
  {% for h in history %}
  {{ h.index }}. {{ h.action }} [location: {{ h.room }}] --> {{ h.observation }}
  {% else %}
  (no actions yet)
  {% endfor %}

  Objects seen in the other rooms visited so far:
  {% for r in rooms_seen %}
  - {{ r.room }}: {{ r.objects|join("; ") }}
  {% else %}
  (no other room visited yet)
  {% endfor %}

  Current location: {{ room }}
  {{ look }}
  Inventory: {{ inventory|join("; ") if inventory else "nothing" }}
  Already focused on: {{ focused|join(", ") if focused else "nothing yet" }}
  {% if failed %}
  Recent actions that failed:
  {% for f in failed %}
  - {{ f.action }} [location: {{ f.room }}] --> {{ f.observation }}
  {% endfor %}
  {% endif %}

  Answer these five questions, using only what the information above tells you:
  Q1 (locate objects): To complete the task, which objects do I need to collect? Please list them and their possible locations one by one.
  Q2 (track objects): Are there any objects that have not been collected yet?
  Q3 (plan subgoals): To complete the task most efficiently, what are the important subgoals to achieve? Please list the subgoals one by one.
  Q4 (track progress): Considering these subgoals, what have I already completed? And which subgoal should I focus on right now?
  Q5 (handle exceptions): Have I made any mistakes that might prevent me from efficiently completing the next subgoal? If any, how should I fix them?

  Answer in five short paragraphs that start with "A1:", "A2:", "A3:", "A4:" and "A5:". Do not write actions yet.

ground: |-
  Task: {{ task }}

  You act only through actions of these types:
  {% for a in action_types %}
  - {{ a.signature }}: {{ a.remark }}
  {% endfor %}
  Write objects and rooms with the names the observations use.
  {% for d in demos %}

  An example: the actions of a successful run on another variation of this task type.
  Task: {{ d.task }}
  {% for act in d.actions %}
  Action {{ loop.index }}: {{ act }}
  {% endfor %}
  {% if d.truncated %}
  (the example is cut here)
  {% endif %}
  {% endfor %}

  Your most recent actions ({{ recent|length }} of the {{ step }} so far, oldest first):
  {% for h in recent %}
  {{ h.index }}. {{ h.action }} [location: {{ h.room }}] --> {{ h.observation }}
  {% else %}
  (no actions yet)
  {% endfor %}

  Current location: {{ room }}
  {{ look }}
  Inventory: {{ inventory|join("; ") if inventory else "nothing" }}
  Already focused on: {{ focused|join(", ") if focused else "nothing yet" }}

  Your analysis so far (answers to Q1-Q5):
  {{ plan }}

  Now take the subgoal to focus on right now (A4, corrected by A5) and write the actions that achieve it, in order. Write one action per line, numbered from 1, in exactly this format and nothing else:
  Action 1: TYPE(arguments)
  Action 2: TYPE(arguments)

reprompt: |-
  None of the lines of your answer could be read as an allowed action ({{ reasons|join("; ") }}). Answer again with only lines such as "Action 1: PICK(metal pot)", using the action types listed above.
