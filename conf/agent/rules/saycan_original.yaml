# SayCan as the released code ran it (docs/released-code.md#f2, baselines/eval_agent_saycan.py with
# run_eval_saycan.sh): prompt=saycan_original (one growing transcript, 5 one-line samples at
# temperature 0.5), the released grounding (F0) with SentenceBERT, the loop stop, 100 moves.
defaults:
  - saycan_schema
  - override /prompt@_global_.prompt: saycan_original
  - _self_

name: saycan_original
step_limit: 100
resolve_ambiguity: false
validity: listed             # the released code tested membership in its lists
grounding:                   # findValidActionNew (eval_utils.py:166-255); the other keys
  nearest: sentence_similarity   # default to the released values (baselines/config.py)
loop_stop: {window: 5, distinct: 2}
