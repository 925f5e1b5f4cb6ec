# prepare → train → evaluate; each stage reuses the artifact its config hashes to.
_target_: recipes.pipeline.pipeline
_partial_: true
