# Swift alone as the released code ran it (docs/released-code.md#f1, baselines/eval_agent_fast_only.py
# with run_eval_single.sh's v4.1 run: 100 moves, no SentenceBERT): the released grounding
# (F0) of Swift's candidates, the loop stop, no ambiguity answers. One override flips a rule,
# e.g. agent.rules.grounding.exclude_recent=0 or agent.rules.loop_stop=null.
defaults:
  - swift_only_schema
  - _self_

name: swift_only_original
step_limit: 100              # --env_step_limit 100 (the released loop also capped 2 × 100 steps)
resolve_ambiguity: false     # F5: no baseline answers "Ambiguous request" prompts
validity: listed             # the released code tested membership in its lists
grounding:                   # findValidActionNew (eval_utils.py:166-255); the other keys
  nearest: shared_words   # default to the released values (baselines/config.py)
loop_stop: {window: 5, distinct: 2}   # fast_only:171: the last 5 recorded actions, 2 strings
