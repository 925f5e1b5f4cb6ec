# Collect oracle trajectories, down-sample, and write the K-window Swift dataset.
_target_: recipes.prepare.prepare
_partial_: true
dry_run: false   # true: print the plan and the preflight checks' findings, run nothing
