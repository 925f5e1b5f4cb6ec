# @package _global_
# Replay a bundle offline (the deterministic simulator, its recorded Swift candidates, its
# cached LLM responses) and report per episode whether every observation and score matched.
recipe:
  _target_: recipes.verify.verify
  _partial_: true
  workers: 1   # simulator workers for the replay
bundle: ???    # the archive recipe=bundle wrote
