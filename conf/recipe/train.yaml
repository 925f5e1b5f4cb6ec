# Fine-tune Swift (model=…) on the prepared dataset (data=…) and export the best checkpoint
# to <artifacts>/swift/<hash>; skipped when it exists (force=true retrains).
_target_: recipes.train.train
_partial_: true
resume: false   # true: continue an interrupted run from its last checkpoint
dry_run: false   # true: print the plan and the preflight checks' findings, run nothing
