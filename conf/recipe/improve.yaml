# @package _global_
# Swift learns from Sage (docs/improve.md): rounds of play (the agent on training
# variations) → harvest (the steps worth imitating, in the contexts Swift saw) → fine-tune
# (from the previous round's Swift, on the oracle data mixed with every harvest so far) →
# evaluate (the new Swift inside the same agent, on the prepared dev variations).
defaults:
  - /schemas/improve/schema@improve
  - _self_

recipe:
  _target_: recipes.improve.improve
  _partial_: true

improve:
  rounds: 3
  play:
    split: train             # the prepared train variations (their gold paths are known)
    variations_per_task: 4   # the first N of them per task; null: all
    allow_test: false        # true: let improve.play.split=test play the test split
  harvest:
    sage_rewarded: true      # Sage-buffer steps whose reward was positive
    min_episode_score: null  # every step of episodes scoring at least this (self-training)
    drop_fatal: true         # never a step that ended in a negative score (−100)
  mix:                       # times each source enters a round's training split
    oracle: 1.0              # (a fractional part is a seeded sample)
    harvested: 1.0
    seed: 0
  max_steps: null            # optimizer steps per round's fine-tune; null: trainer.max_steps
  dev_variations_per_task: null   # the prepared dev variations evaluated per task; null: all
  test: false                # also evaluate every round on eval= (its own split, data.tasks)
  price_model: gpt-4-0613    # dollars for unpriced calls (the expert, local models); null: none
