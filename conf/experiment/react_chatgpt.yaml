# @package _global_
# ReAct with gpt-3.5-turbo (paper Table 3, 19.77 overall). Needs OPENAI_API_KEY.
defaults:
  - react_gpt4
  - override /llm: gpt35

agent:
  paper_row: react_chatgpt
