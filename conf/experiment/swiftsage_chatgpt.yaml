# @package _global_
# SwiftSage with gpt-3.5-turbo (paper Table 3, 62.22 overall). Needs OPENAI_API_KEY.
defaults:
  - swiftsage_gpt4
  - override /llm: gpt35

agent:
  paper_row: swiftsage_chatgpt
