# @package _global_
# Reflexion with gpt-3.5-turbo (paper Table 3, 23.41 overall). Needs OPENAI_API_KEY.
defaults:
  - reflexion_gpt4
  - override /llm: gpt35

agent:
  paper_row: reflexion_chatgpt
