"""The scripted Swift and Sage that drive both the released loop and ours, and the
perturbed actions of the rule-level comparison: pure functions of simulator text.

Swift's beams are derived from the Swift input's step, look and inventory (the v4 format
both sides render); Sage's answers from the current look and inventory, which the harness
knows, never from how a prompt is worded. Each draws from a generator seeded with a CRC of
its inputs, so the same state gives the same answer on both sides.
"""

from __future__ import annotations

import random
import re
import zlib
from collections.abc import Sequence

ROOM_NAMES = (
    "hallway",
    "greenhouse",
    "kitchen",
    "bathroom",
    "outside",
    "workshop",
    "art studio",
    "foundry",
    "bedroom",
    "living room",
)
_TIME = re.compile(r"Time: (\d+);")
_LOOK = re.compile(r"Current environment: (.*?) </s> ")
_INVENTORY = re.compile(r"Current inventory: (.*?) </s> ")
_ARTICLE = re.compile(r"^(?:an?|the) ")
_ROOM = re.compile(r"called the ([a-z ]+?)\.")
_DOOR = re.compile(r"door to (?:the )?([a-z ]+?)(?: \(|$|\.|,)")


def seeded(*parts: object) -> random.Random:
    """A generator seeded from ``parts`` (stable across processes)."""
    return random.Random(zlib.crc32("\x1f".join(map(str, parts)).encode()))


def objects_of(text: str) -> list[str]:
    """The object names a look or inventory lists (``a substance called X`` → ``X``)."""
    text = text.replace("\n", "|").replace("\t", "|")
    if "You also see:" in text:
        text = text[: text.index("You also see:")]
    if "you see:" in text:
        text = text[text.index("you see:") + len("you see:") :]
    names: list[str] = []
    for segment in text.split("|"):
        name = segment.strip()
        name = re.split(r"[.(]| On | In it", name, maxsplit=1)[0].strip()
        name = name.replace("substance called ", "").strip()
        name = _ARTICLE.sub("", name).strip()
        if name and name not in ("agent", "air") and len(name) < 40 and name not in names:
            names.append(name)
    return names


def rooms_of(look: str) -> list[str]:
    """The room the look is in, then the rooms its doors lead to."""
    rooms = [m.strip() for m in _ROOM.findall(look.split(".")[0] + ".")]
    rooms += [m.strip() for m in _DOOR.findall(look.replace("|", "\n"))]
    return list(dict.fromkeys(r for r in rooms if r))


def misspell(text: str, rng: random.Random) -> str:
    """Two neighbouring letters of one word swapped."""
    words = text.split()
    long = [i for i, w in enumerate(words) if len(w) > 3]
    if not long:
        return text + "s"
    i = rng.choice(long)
    j = rng.randrange(len(words[i]) - 1)
    w = words[i]
    words[i] = w[:j] + w[j + 1] + w[j] + w[j + 2 :]
    return " ".join(words)


def actions_for(look: str, inventory: str, rng: random.Random) -> list[str]:
    """Plausible ScienceWorld actions in this state (some invalid), in a drawn order."""
    seen, held, rooms = objects_of(look), objects_of(inventory), rooms_of(look)
    here = rooms[0] if rooms else "kitchen"
    objects = seen + held or ["table"]
    out = ["wait", "wait1", "look around", "fly to the moon"]
    for o in objects:
        out += [
            f"look at {o}",
            f"pick up {o}",
            f"open {o}",
            f"examine {o}",
            f"focus on {o}",
            f"activate {o}",
            f"move {o} to {rng.choice(objects)}",
            f"pour {o} into {rng.choice(objects)}",
            f"use {o} on {rng.choice(objects)}",
            f"mix {o}",
            f"pick up {o} in {here}",
            f"look at {o} in inventory",
        ]
    for r in [*rooms, *ROOM_NAMES]:
        out += [f"go to {r}", f"teleport to {r}", f"open door to {r}"]
    out += ["go to green house", "focus on adult frog", "focus on baby frog", "wait5"]
    rng.shuffle(out)
    return out


def perturbed(action: str, rng: random.Random, rooms: Sequence[str]) -> str:
    """One perturbation of ``action``: case, spelling, a suffix, a verb or a wait."""
    kind = rng.randrange(8)
    if kind == 0:
        return action.upper()
    if kind == 1:
        return misspell(action, rng)
    if kind == 2:
        return f"{action} in {rng.choice(list(rooms) or ['kitchen'])}"
    if kind == 3:
        return f"{action} in inventory"
    if kind == 4 and action.startswith(("teleport to", "open door to")):
        return "go to " + action.split(" to ", 1)[1]
    if kind == 5:
        return action.replace("adult", "baby") if "adult" in action else action + " "
    if kind == 6:
        return rng.choice(["wait5", "wait1", "wait", "look around "])
    return action.capitalize()


def swift_beams(context: str, k: int = 5) -> list[str]:
    """Swift's ranked beams for a v4 Swift input: from its step, look and inventory."""
    step = _TIME.search(context)
    look = _LOOK.search(context)
    inventory = _INVENTORY.search(context)
    look_text = look.group(1) if look else ""
    inv_text = inventory.group(1) if inventory else ""
    rng = seeded("swift", step.group(1) if step else "", look_text, inv_text)
    pool = actions_for(look_text, inv_text, rng)
    rooms = rooms_of(look_text)
    beams: list[str] = []
    for action in pool:
        if len(beams) == k:
            break
        beam = perturbed(action, rng, rooms) if rng.random() < 0.3 else action
        if beam not in beams:
            beams.append(beam)
    return beams


_FORMAL = (
    ("TELEPORT", 1),
    ("PICK", 1),
    ("OPEN", 1),
    ("LOOK", 1),
    ("FOCUS", 1),
    ("MOVE", 2),
    ("WAIT", 0),
    ("EXAMINE", 1),
    ("ACTIVATE", 1),
    ("READ", 1),
    ("POUR", 2),
    ("USE", 2),
    ("MIX", 1),
)


def sage_plan(look: str, inventory: str) -> str:
    """A plan in the answer format both prompts ask for (its wording decides nothing)."""
    objects = objects_of(look)[:3]
    return (
        f"Answer 1: {', '.join(objects) or 'nothing'}.\nAnswer 2: none.\n"
        "Answer 3: collect them, then focus.\nAnswer 4: the first subgoal.\n"
        "Answer 5: no mistakes."
    )


def sage_actions(look: str, inventory: str, score: int) -> str:
    """A grounding answer: 2–5 formal actions on this state's objects and rooms, each
    with a guessed observation (sometimes an action, sometimes none)."""
    rng = seeded("sage", look, inventory, score)
    objects = objects_of(look) + objects_of(inventory) or ["table"]
    rooms = [*rooms_of(look), *ROOM_NAMES]
    lines = []
    for i in range(rng.randrange(2, 6)):
        name, arity = rng.choice(_FORMAL)
        if name == "TELEPORT" or (name == "EXAMINE" and rng.random() < 0.3):
            args = [rng.choice(rooms)]
        else:
            args = [rng.choice(objects) for _ in range(arity)]
        formal = f"{name}({', '.join(args)})"
        guess = rng.choice(
            [
                "",
                f" --> You {name.lower()} the {args[0] if args else 'time'}.",
                f" --> pick up {rng.choice(objects)}",
                " --> nothing happens.",
            ]
        )
        lines.append(f"Action {i + 1}: {formal}{guess}")
    return "\n".join(lines)


def sage_select(prompt: str, look: str) -> str:
    """The buffer repair's choice: one of the prompt's ``- candidate`` lines, or ``none``."""
    candidates = [line[2:] for line in prompt.splitlines() if line.startswith("- ")]
    rng = seeded("select", look, len(candidates))
    if not candidates or rng.random() < 0.25:
        return "none"
    return rng.choice(candidates)


def sage_reply(prompt: str, look: str, inventory: str, score: int) -> str:
    """Sage's answer to a prompt of either side: the kind of call read from the prompt's
    last message (select, plan or grounding), the content from the current state."""
    if "Selected action:" in prompt:
        return sage_select(prompt, look)
    if "Question 1" in prompt:
        return sage_plan(look, inventory)
    return sage_actions(look, inventory, score)


def first_difference(ours: Sequence[object], theirs: Sequence[object]) -> int | None:
    """The first index where two sequences differ (a length difference counts), else None."""
    for i, (a, b) in enumerate(zip(ours, theirs, strict=False)):
        if a != b:
            return i
    return None if len(ours) == len(theirs) else min(len(ours), len(theirs))


def react_reply(look: str, inventory: str, score: int, calls: int) -> str:
    """ReAct's next line: a thought now and then, else an action on this state's objects
    (``calls``: the LLM calls of the episode so far, so a thought is not repeated)."""
    rng = seeded("react", look, inventory, score, calls)
    if rng.random() < 0.2:
        return "think: I should look for the objects the task needs."
    pool = actions_for(look, inventory, rng)
    action = pool[0]
    return perturbed(action, rng, rooms_of(look)) if rng.random() < 0.3 else action
