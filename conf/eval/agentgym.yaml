# AgentGym's ScienceWorld protocol (WooooDyy/AgentGym: agentenv-sciworld/, agentenv/ and
# its AgentEval test set): ScienceWorld loaded without simplifications and stopped after
# 100 simulator moves (ScienceWorldEnv's default envStepLimit, which its server keeps).
defaults:
  - test10
  - _self_

name: agentgym
split: test
# AgentEval's 200 ScienceWorld items (item_id "sciworld_<n>": item n of the server's list,
# swiftsage.env.agentgym.agentgym_item(n) -> (task, variation)) are published only on
# Hugging Face (AgentGym/AgentEval), not in the repository; list them with
# '++eval.episodes={TASK: [VARIATION, ...]}' (and eval.split where they fall).
episodes: {}
variations_per_task: 0
step_limit: 100      # the simulator's moves (reset's `look around` is one of them)
limit_moves: true
simplifications: ""
source: "AgentGym (Xi et al., 2024), WooooDyy/AgentGym agentenv-sciworld and agentenv"
notes: >-
  Items: the server numbers every variation (train, dev and test) of 23 tasks in
  ScienceWorld's order, leaving out 5-1, 5-2, 9-x and 10-x (environment.py's exceptions);
  2-3 is not left out, so each item after 2-3's 300 shifts by 300 from a list without it,
  which is how AgentGym issue #49 finds training items inside the evaluation set (its 61
  is the reporter's count; AgentEval's list is not in the repository to check). Rounds:
  the agent's turns are capped by the evaluation script, not the server (base_eval.py
  max_round default 6; AgentGym-RL's examples/eval/sciworld_eval.sh max_rounds=30).
  Score and success (AgentGym-RL issue #16): an item's reward is the simulator's last
  score, 0-100 and −100 after a fatal action, and AgentGym's Score is their mean
  (controller/utils.py, Evaluator.eval); its Success counts rewards equal to 1 or 100;
  AgentGym-RL prints Avg@k, the mean score, and Pass@k, the share of items whose best score
  is above 0 (verl/agent_trainer/main_generation.py), not a share reaching 100. Our Score
  is the lenient score (a −100 counts as the last non-negative score; Strict: 0) and
  Success means 100. The published rows are from the AgentGym paper's table; the
  repository does not print them, so they were not checked against a source here. How many
  gold paths fit its limit depends on the items, so the oracle's check (agent=oracle, or
  benchmarks/protocols.py) runs once they are listed.
published:
  - {model: "GPT-4-Turbo", score: 14.38, source: "AgentGym paper, SciWorld column (not in the repository; unchecked)"}
  - {model: "AgentEvol (Llama-2-7B)", score: 38.00, source: "AgentGym paper, SciWorld column (not in the repository; unchecked)"}
