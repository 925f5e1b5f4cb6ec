# The gold-path expert of the imitation loop (recipe=improve, docs/improve.md): not a model.
# It answers Sage's plan and grounding prompts with the next actions of the episode's gold
# path, found among the prepared trajectories from the prompt's task and history. Offline,
# no key; it reads the sage_paper prompt layout and assumes the easy setting.
defaults:
  - /schemas/llm/schema@_here_
  - _self_

name: gold_expert
model: gold_expert/gold-path-v4   # v4 reads `pour a into b` as its own pour; earlier cached answers are not reused
max_tokens: 256
custom_provider:
  _target_: swiftsage.improve.expert_llm.GoldPathExpertLLM
  trajectories: ${paths.artifacts}/trajectories   # every gold store recipe=prepare wrote
  actions_per_plan: 5                             # gold actions per Sage buffer
