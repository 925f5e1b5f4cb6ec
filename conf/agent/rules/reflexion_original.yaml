# Reflexion as the released code ran it (docs/released-code.md#f4, baselines/eval_agent_reflexion.py
# with run_eval_reflexion.sh): react_original's rules in each of up to 10 trials, stopping at a
# 100; the last 3 reflections shown (prompt=reflexion_original: the retry ladder and the
# released reflection prompt's structure, without its ALFWorld examples [Q-33]).
defaults:
  - reflexion_schema
  - override /prompt@_global_.prompt: reflexion_original
  - _self_

name: reflexion_original
step_limit: 100
resolve_ambiguity: false
validity: listed             # the released code tested membership in its lists
max_thoughts: null
think_turns_count: true      # [Q-32]
max_turns: 200
grounding:
  nearest: shared_words
loop_stop: {window: 5, distinct: 2}
max_trials: 10               # --num_trials 10
memory_size: 3               # memory[-3:], in the step prompt and in the reflection prompt
