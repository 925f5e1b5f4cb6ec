# Reflexion (paper §2.3, §4.2): ReAct over several trials per variation, a reflection written
# after each failed one and shown in the next; score: the best trial. Its rules and prompt are
# a preset: agent/rules=reflexion_paper (the default: up to 4 trials, prompt=reflexion_paper)
# or reflexion_original (the released code's, docs/released-code.md#f4).
defaults:
  - reflexion_schema
  - rules: reflexion_paper
  - _self_

name: reflexion
paper_row: reflexion_gpt4
uses_swift: false
uses_llm: true
step_limit: ${agent.rules.step_limit}               # set: overrides eval.step_limit
resolve_ambiguity: ${agent.rules.resolve_ambiguity} # set: overrides env.resolve_ambiguity
validity: ${agent.rules.validity}   # listed | accepted; set: overrides the preset's
parts: [llm, prompt, demos]   # built once per run (swiftsage.agents.factory)
build:
  _target_: swiftsage.agents.reflexion.ReflexionAgent
  _partial_: true
  fallback_action: ${agent.rules.fallback_action}
  max_thoughts: ${agent.rules.max_thoughts}
  think_turns_count: ${agent.rules.think_turns_count}
  max_turns: ${agent.rules.max_turns}
  grounding: ${agent.rules.grounding}
  loop_stop: ${agent.rules.loop_stop}
  placeholder: ${agent.rules.placeholder}
  validity: ${agent.validity}
  max_trials: ${agent.rules.max_trials}
  success_score: ${agent.rules.success_score}       # a trial below this score is a failure
  memory_size: ${agent.rules.memory_size}           # the last N reflections shown (null: all)
