# prepare → train → evaluate; each stage reuses the artifact its config hashes to.
_target_: recipes.pipeline.pipeline
_partial_: true
dry_run: false   # true: print the plan and the preflight checks' findings, run nothing
