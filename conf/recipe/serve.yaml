# @package _global_
# ScienceWorld over HTTP with AgentGym's `agentenv-sciworld` API (serve/: address, token,
# worlds); the worlds are env/'s deterministic ones, spread over env.num_workers JVMs.
defaults:
  - /serve: default
recipe:
  _target_: recipes.serve.serve
  _partial_: true
hydra:
  output_subdir: null   # no .hydra/ copy of the config (it could name the token)
