# Play the agent on the eval/ variations; results, plots and W&B from episodes.jsonl.
_target_: recipes.evaluate.evaluate
_partial_: true
