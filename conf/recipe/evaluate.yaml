# Play the agent on the eval/ variations; results, plots and W&B from episodes.jsonl.
_target_: recipes.evaluate.evaluate
_partial_: true
dry_run: false   # true: print the plan and the preflight checks' findings, run nothing
