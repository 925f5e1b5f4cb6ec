# Sage's prompts with the released SwiftSage code's structure (docs/released-code.md#c1 to #c9): the
# parts, their order, what each includes, the history condensation, the answer parser, the
# re-prompt and the buffer-repair selection follow the released code (quirks flagged as
# [Q-n] under `original`); every word is our own. Each prompt is a single user message.
# Templates are Jinja2 (trim_blocks, lstrip_blocks, strict undefined). Bump `version` when
# the wording changes: the golden-render tests pin the output of each version.
defaults:
  - /schemas/prompt/schema@_here_
  - _self_

name: sage_original
version: 1
style: original
sage_class: swiftsage.sage.original.OriginalSage
system: null              # C1.3: one user message, no system message

demos:
  count: 2                # C4: two demonstrations per task for grounding, the first for planning
  single: ["5-1", "5-2", "10-1", "10-2"]  # C4: the released indices 10, 11, 23, 24 have one
  max_actions: 45         # the longest released demonstration has 45 lines
  skip_prefixes: ["open door", "close door", "look around"]
  go_as_teleport: true    # the released demonstrations teleport (evaluation uses `easy`)
  collapse_pairs: true    # "repeat the previous two actions N more times" lines (C4)
  observation_chars: 200

# The released parser's rules are the schema's defaults (OriginalConfig, sage/config.py),
# except these two, whose defaults keep the behaviour runs had before they were named
original:
  formal_keeps_spaces: true   # C6.4: `focus on a  b` → `FOCUS(a  b)`, its spaces as written
  formal_literals: {"CHOOSE(0)": "0", "CHOOSE(1)": "1"}   # C6.3/C6.4, tried first both ways

# The formal types the released parser reads (recover_action, DU:477-521) and writes back
# (formalize_action, DU:523-559), with their names and aliases as written there (matched
# case-sensitively). `listed` types are shown to the LLM in this order (C3.18).
action_types:
  - name: WAIT
    signature: WAIT()
    remark: let time pass until something is done, e.g. an object on the stove boils
    forms: ["wait"]
    write_only: ["wait {0}"]
    reads: ["wait1"]
  - name: TELEPORT
    signature: TELEPORT(room)
    remark: go straight to a room, e.g. TELEPORT(kitchen)
    forms: ["teleport to {0}"]
  - name: READ
    signature: READ(object)
    remark: read something written, such as a recipe or a book
    forms: ["read {0}"]
  - name: PICK
    signature: PICK(object)
    remark: take an object into your inventory
    forms: ["pick up {0}"]
    aliases: [PICKUP, PICK_UP]
  - name: OPEN
    signature: OPEN(object)
    remark: open something with a door before searching it or putting things in, e.g. OPEN(freezer)
    forms: ["open {0}"]
  - name: ACTIVATE
    signature: ACTIVATE(object)
    remark: switch a device on (a sink, a stove) so that it can be used
    forms: ["activate {0}"]
    aliases: [TURN_ON]
  - name: DEACTIVATE
    signature: DEACTIVATE(object)
    remark: switch a device off
    forms: ["deactivate {0}"]
    aliases: [TURN_OFF]
  - name: EXAMINE
    signature: EXAMINE(object)
    remark: inspect an object closely, e.g. EXAMINE(apple); a location cannot be examined
    forms: ["examine {0}"]
    aliases: [OBSERVE]
  - name: CONNECT
    signature: CONNECT(object)   # [Q-19] shown with one argument, read only with two
    remark: join two objects so that they work together
    forms: ["connect {0} to {1}"]
  - name: MOVE
    signature: MOVE(object, place)
    remark: put an object into or onto a place
    forms: ["move {0} to {1}"]
    aliases: [PLACE]
  - name: USE
    signature: USE(object A, object B)
    remark: use object A on object B, e.g. USE(thermometer in inventory, water) to take the water's temperature
    forms: ["use {0} on {1}"]
  - name: MIX
    signature: MIX(container)
    remark: stir what a container holds, e.g. MIX(cup containing sugar and water)
    forms: ["mix {0}"]
  - name: DUNK
    signature: DUNK(object A, object B)
    remark: dip object A into object B
    forms: ["dunk {0} into {1}"]
  - name: DROP
    signature: DROP(object A, object B)
    remark: let go of object A, into object B when given
    forms: ["drop {0}", "drop {0} in {1}"]
  - name: POUR
    signature: POUR(object A, object B)
    remark: empty object A into container B, e.g. POUR(red paint, glass cup)
    forms: ["pour {0} into {1}"]
    reads: ["pour {0} in {1}"]
  - name: FOCUS
    signature: FOCUS(object)
    remark: focus on an object the task description asks for (a substance, a plant, an animal…)
    forms: ["focus on {0}"]
  # read and written, never shown to the LLM
  - name: SEE
    signature: SEE()
    remark: look around
    forms: ["look around"]
    listed: false
  - name: LOOK
    signature: LOOK(object)
    remark: look at an object
    forms: ["look at {0}"]
    listed: false
  - name: GO
    signature: GO(room)
    remark: go to a room
    forms: ["go to {0}"]
    listed: false
  - name: OPEN_DOOR
    signature: OPEN_DOOR(room)
    remark: open the door to a room
    forms: ["open door to {0}"]
    listed: false
  - name: CLOSE_DOOR
    signature: CLOSE_DOOR(room)
    remark: close the door to a room
    forms: ["close door to {0}"]
    listed: false
  - name: CLOSE
    signature: CLOSE(object)
    remark: close an object
    forms: ["close {0}"]
    listed: false

# C2 planning prompt: the parts in the released order (C2.1-C2.23).
plan: |-
  You are a seasoned science teacher. You coach students through hands-on experiments with advice they can act on and with what you know about the world.
  You once carried out a science experiment successfully; here is what you did, step by step.
  {% if demo %}
  Example task: {{ demo.task }}
  {% for s in demo.steps %}
  - (in {{ s.room }}) Action: {{ s.action }} --> {{ s.observation }}
  {% endfor %}
  {% endif %}
  Now I am doing a new experiment much like that one: {{ task|replace("Your", "my") }}
  The world has these rooms: art studio, workshop, kitchen, living room, bedroom, bathroom, foundry, greenhouse, outside, and a hallway that joins them.
  So far I have taken some actions, with these observations:
  {% for h in history %}
  {% if h.kind == "move" %}
  - {{ loop.index }}. {{ h.observation }}
  {% elif h.kind == "repeat" %}
  - {{ loop.index }}. (the entry above happened {{ h.count }} more times)
  {% elif lite %}
  - {{ loop.index }}. In {{ h.location }}, {{ h.observation }}
  {% else %}
  - {{ loop.index }}. In {{ h.location }}, {{ h.action }} --> {{ h.observation }}
  {% endif %}
  {% endfor %}
  {% if rooms_before %}
  What I saw in rooms I visited before:
  {% for r in rooms_before %}
  In {{ r.room }}: {{ r.look }}
  {% endfor %}
  {% endif %}
  * Where I am now *: {{ look }}
  {{ inventory|replace("Your ", "My ") }}
  {% if focused %}
  Note: I have already used FOCUS on: {{ focused|map("replace", "focus on", "")|join(", ") }}
  {% else %}
  Note: I have not used FOCUS on anything yet.
  {% endif %}
  I am not sure what to do next.
  {% if swift_hint %}
  My intuition says "{{ swift_hint }}" could be a sensible next action, but I am not confident.
  {% endif %}
  {% if failed %}
  Some of my earlier actions gave these errors:
  {% for f in failed %}
  {{ f }}
  {% endfor %}
  {% endif %}
  Please go over the task description and the observations, then answer the questions below so that I can plan the next subgoal efficiently.
  Question 1: What substances and objects must I collect to do the task efficiently? List each one with the places where it may be. Leave out protective gear; I already wear it.
  Question 2: Given your answer to Question 1, which of these are not in my inventory yet, and in which rooms should I look for them? Some items you name may not exist here; then let's use similar ones that do. Keep in mind that I cannot act with items I have not collected.
  Question 3: Which important subgoals lead to the goal most efficiently? List at most five. Include the 'focus on' subgoals the task description asks for. Focusing is possible ONLY on these items: {{ to_focus|join(", ") }}! Do NOT focus on anything else. Any focus subgoal you list must be named and required by the task.
  Question 4: Which of these subgoals have I finished, judging by the observations, and which should I work on right now? They may call for everyday knowledge: recall the relevant properties of the objects or animals, think step by step, write down the useful facts, and use them to decide or compare where needed. Then list the next subgoals from that knowledge and the current observations.
  Question 5: Judging by the observations, did I make mistakes that keep me from finishing the next subgoals? Did I forget to go somewhere to pick something up, or to open, activate or move something? Did I repeat an action too often? If so, how do I fix it?
  Don't look for books or computers to find information; rely on your own commonsense knowledge to decide (e.g. about properties of objects and animals).
  Read the task description carefully and answer the questions one at a time, step by step and briefly. Thank you!

# C3 grounding prompt: the parts in the released order (C3.1-C3.23).
ground: |-
  You are a seasoned science teacher who coaches students through experiments. An experiment is done as a sequence of actions.
  The world has these locations: art studio, workshop, kitchen, living room, bedroom, bathroom, foundry, greenhouse, outside, and a hallway that joins them.
  You have carried out similar experiments successfully; here are their action histories.
  {% for d in demos %}
  Example task {{ loop.index }}: {{ d.task }}
  {% for s in d.lines %}
  {% if s.kind == "repeat" %}
  Repeat the two actions above {{ s.count }} more times.
  {% else %}
  - (in {{ s.room }}) Action: {{ s.formal }} --> {{ s.observation }}
  {% endif %}
  {% endfor %}
  {% endfor %}
  Now, in a new experiment much like the examples: {{ task|replace("Your", "my") }}
  Here are my last {{ history_size }} actions and what I observed:
  {% for h in history %}
  {% if h.kind == "repeat" %}
  (the action above was repeated {{ h.count }} times)
  {% else %}
  - (in {{ h.location }}) Action: {{ h.formal }} --> {{ h.observation }}
  {% endif %}
  {% endfor %}
  {% if focused %}
  Note: I have already used FOCUS on: {{ focused|map("replace", "focus on", "")|join(", ") }}
  {% else %}
  Note: I have not used FOCUS on anything yet.
  {% endif %}
  Still, what I did so far does not finish the task, and I don't know the next steps.
  {% if failed %}
  Some of my earlier actions gave these errors:
  {% for f in failed %}
  {{ f }}
  {% endfor %}
  {% endif %}
  I asked my teacher, and the teacher gave me this advice:
  {{ plan|replace("Question", "Answer")|replace("Answer", "Advice") }}

  What I see here now: {{ look }}
  {{ inventory }}
  Which actions should I take next, here, to complete the next subgoal?
  If a suggested subgoal needs knowledge to decide (e.g. finding or comparing properties of objects and animals), please make that decision for me.
  Use ONLY these action types:
  {% for a in action_types %}
  - {{ a.signature }} : {{ a.remark }}
  {% endfor %}
  Important! FOCUS may be used only on these items: {{ to_focus|join(", ") }} .
  Do not FOCUS on anything else; use FOCUS only as the task description requires, and focus on the item itself rather than its container.
  Turn the unfinished subgoal into a short sequence of concrete actions of the types above. NO OTHER ACTION TYPES. Follow the format of the example tasks.
  Don't look for books or computers to find information; rely on your own commonsense knowledge to decide (e.g. about properties of objects and animals).
  Remember: I can only act on objects in my current location or my inventory!
  Write the answer in this format:
  Action 1: [...] -->
  Action 2: [...] -->
  ...

# C7: the corrective follow-up, after the grounding prompt and the first answer.
reprompt: |-
  That answer did not work: I cannot use those actions to finish the next subgoal or the task. Please think again and write the actions anew.
  Remember that I can only act on objects in my current location or my inventory; if an object I need is elsewhere, teleport there first.
  Write the answer in this format:
  Action 1: [...] -->
  Action 2: [...] -->
  ...

# C9: the buffer repair's choice among valid actions (Sage.select_valid).
select: |-
  We are playing a text game.
  {{ look }}
  {{ inventory }}
  These actions are possible:
  {% for c in candidates %}
  - {{ c }}
  {% endfor %}

   My goal is this: {{ goal if goal is not none else "None" }}, but my action '{{ action }}' is not among the possible ones.
  Think about the objects in the room and in my inventory and about my goal, then pick the best replacement from the list. If none of them fits, answer 'none'.
  Selected action:
