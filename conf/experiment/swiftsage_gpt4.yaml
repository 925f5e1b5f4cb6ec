# @package _global_
# The paper's Table 1 row (84.68 overall): prepare → train flan-t5-large → evaluate
# SwiftSage with GPT-4 on the 270 test episodes. Needs OPENAI_API_KEY.
# model=swift_sw evaluates the released Swift checkpoint instead of training one.
defaults:
  - override /recipe: pipeline
  - override /agent: swiftsage
  - override /llm: gpt4
  - override /data: paper
  - override /model: flan_t5_large
  - override /trainer: gpu
  - override /eval: test10
