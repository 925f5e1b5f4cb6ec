# SayCan, the paper's rules (§2.3, §4.2) with its prompt (prompt=saycan_paper): the LLM lists
# its top 5 actions, SentenceBERT ranks every valid action against them; eval.step_limit.
defaults:
  - /schemas/agent/rules/saycan_schema@_here_
  - override /prompt@_global_.prompt: saycan_paper
  - _self_

name: saycan_paper
