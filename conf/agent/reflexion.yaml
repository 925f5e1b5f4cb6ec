# Reflexion (paper §2.3, §4.2): ReAct plus up to 4 trials per variation, a reflection written
# after each failed one and shown in the next (prompt=reflexion_paper). Score: the best trial.
defaults:
  - override /prompt@_global_.prompt: reflexion_paper
  - _self_

name: reflexion
paper_row: reflexion_gpt4
uses_swift: false
uses_llm: true
parts: [llm, prompt, demos]   # built once per run (swiftsage.agents.factory)
build:
  _target_: swiftsage.agents.reflexion.ReflexionAgent
  _partial_: true
  fallback_action: look around
  max_thoughts: 2
  max_trials: 4
  success_score: 100              # a trial below this score is a failure
