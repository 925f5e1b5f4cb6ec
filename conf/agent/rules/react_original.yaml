# ReAct as the released code ran it (docs/released-code.md#f3, baselines/eval_agent_react.py with
# run_eval_react.sh): prompt=react_original (one growing transcript, one line at temperature
# 0), the released grounding (F0) by shared words, thoughts as recorded turns [Q-32], the
# loop stop, 100 moves and 200 turns.
defaults:
  - react_schema
  - override /prompt@_global_.prompt: react_original
  - _self_

name: react_original
step_limit: 100
resolve_ambiguity: false
validity: listed             # the released code tested membership in its lists
max_thoughts: null           # any number of thoughts in a row
think_turns_count: true      # [Q-32]
max_turns: 200               # max_steps = 2 × env_step_limit, thoughts included
grounding:                   # findValidActionNew (eval_utils.py:166-255); the other keys
  nearest: shared_words   # default to the released values (baselines/config.py)
loop_stop: {window: 5, distinct: 2}
