# @package _global_
# SayCan with gpt-3.5-turbo (paper Table 3, 25.22 overall). Needs OPENAI_API_KEY.
defaults:
  - saycan_gpt4
  - override /llm: gpt35

agent:
  paper_row: saycan_chatgpt
