# @package _global_
# The paper's Table 1 row (84.68 overall): prepare → train flan-t5-large → evaluate
# SwiftSage with GPT-4 on the 270 test episodes. Needs OPENAI_API_KEY.
# model=swift_sw evaluates the released Swift checkpoint instead of training one.
# The switch, focus and buffer rules are the released code's (switch=original, the code
# behind the paper's numbers); `switch=paper` runs the paper's description instead.
defaults:
  - override /recipe: pipeline
  - override /agent: swiftsage
  - override /switch: original
  - override /prompt: sage_original
  - override /llm: gpt4
  - override /data: paper
  - override /model: flan_t5_large
  - override /trainer: gpu
  - override /eval: test10
