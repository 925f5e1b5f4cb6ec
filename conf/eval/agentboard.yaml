# AgentBoard's ScienceWorld protocol (hkust-nlp/AgentBoard: agentboard/tasks/scienceworld.py,
# agentboard/environment/scienceworld_env.py, eval_configs/main_results_all_tasks.yaml).
defaults:
  - test10
  - _self_

name: agentboard
split: test
# its items and their progress labels are data/scienceworld/test.jsonl, which the
# repository does not ship (it is downloaded separately); list its (env_name, var) pairs
# with '++eval.episodes={TASK: [VARIATION, ...]}'
episodes: {}
variations_per_task: 0
step_limit: 30       # max_num_steps 30 agent steps, and envStepLimit 30 simulator moves
limit_moves: true
simplifications: "selfWateringFlowerPots,openContainers,openDoors,noElectricalAction"
source: "AgentBoard (Ma et al., 2024), hkust-nlp/AgentBoard tasks/scienceworld.py and eval_configs"
notes: >-
  AgentBoard applies the four simplifications to every item (build_simplification_str),
  noElectricalAction included, which ScienceWorld refuses for the electrical tasks (3-x).
  Its metric is the progress rate, the share of an item's labelled subgoals (regular
  expressions over observations, in test.jsonl) matched so far, and success means all of
  them matched. Our records keep every observation, so the progress rate is a function of
  them, but the labels are not in the repository, so it is not computed here; Score and
  Success are ScienceWorld's. No published rows are printed for it. How many
  gold paths fit its limit depends on the items, so the oracle's check (agent=oracle, or
  benchmarks/protocols.py) runs once they are listed.
