# Render evaluation runs side by side (recomputed from their episodes.jsonl).
_target_: recipes.report.report
_partial_: true
runs: null        # run folders; null: every run under <outputs>/runs
eval_name: null   # only runs of this eval/ option (e.g. test10)
