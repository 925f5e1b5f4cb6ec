# One replayable archive of an evaluation run: config, records (with Swift's candidates),
# the LLM responses it used, its demonstrations' trajectories, checkpoint id and versions.
_target_: recipes.bundle.bundle
_partial_: true
run: ???     # the run folder (<outputs>/runs/<agent>/<hash>)
out: null    # the archive; null: <run>/bundle.tar.gz
