"""``python run.py --help``: the config groups with their options, the experiments, and the
overrides people use, read from the YAML files under ``conf/`` (Hydra's help template)."""

from __future__ import annotations

from pathlib import Path

from swiftsage.config.overrides import group_options

# groups composed inside others or picked by experiments, not on the command line
_HIDDEN_GROUPS = ("agent/rules", "quickstart")
COMMON_OVERRIDES = (
    ("recipe.dry_run=true", "print the plan (stages, what is cached, estimates) and stop"),
    ("preflight.check_keys=false", "skip the 1-token call that checks each paid LLM's key"),
    ("trainer=cpu", "train and run Swift on the CPU (no GPU)"),
    ("model=t5_tiny data=tiny", "a tiny Swift on tiny data: offline, minutes on a CPU"),
    ("llm=smollm2_local", "an offline Sage LLM, no key"),
    ("eval=smoke", "two short tasks, two variations each"),
    ("llm.budget.max_usd=5", "stop live LLM calls once they have cost this much"),
    ("force=true", "redo a stage even when its artifact exists"),
    ("progress=false", "no progress bars"),
    ("-m agent=oracle,swift_only", "a sweep: one run per value (outputs/multirun/<recipe>/...)"),
)


def describe(option: Path, width: int = 88) -> str:
    """The first sentence of an option's leading comment (after any ``# @package`` line),
    cut to ``width`` characters."""
    words = []
    for line in option.read_text().splitlines():
        text = line.strip()
        if not text.startswith("#"):
            break
        if not text.startswith("# @package"):
            words.append(text.lstrip("#").strip())
    sentence = " ".join(words).split(". ")[0].rstrip(".:")
    return sentence if len(sentence) <= width else sentence[: width - 1].rstrip() + "…"


def help_page(conf_dir: Path) -> str:
    """The page, ready for Hydra's template (a literal ``$`` doubled)."""
    groups = {g: o for g, o in group_options(conf_dir).items() if g not in _HIDDEN_GROUPS}
    experiments = groups.pop("experiment", [])
    width = max(len(g) for g in groups)
    lines = [
        "swiftsage: SwiftSage (Swift + Sage) on ScienceWorld.",
        "",
        "usage: python run.py [recipe=NAME] [+experiment=NAME] [GROUP=OPTION] [key=value ...]",
        "  With no arguments it prints the plan of the default run and these experiments.",
        "",
        "Config groups (GROUP=OPTION):",
        *(f"  {g:<{width}}  {', '.join(o)}" for g, o in groups.items()),
        "",
        "Experiments (+experiment=NAME):",
        *(
            f"  {name:<18} {describe(conf_dir / 'experiment' / f'{name}.yaml')}"
            for name in experiments
        ),
        "",
        "Common overrides:",
        *(f"  {o:<30} {what}" for o, what in COMMON_OVERRIDES),
        "",
        "More: python run.py --cfg job (the composed config), --hydra-help (Hydra's flags),",
        "docs/first-run.md (a first run, step by step).",
    ]
    return "\n".join(lines).replace("$", "$$")
