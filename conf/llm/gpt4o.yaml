# GPT-4o (a pinned snapshot): cheaper and faster than GPT-4. Key: OPENAI_API_KEY.
defaults:
  - /schemas/llm/schema@_here_
  - _self_

name: gpt4o
model: gpt-4o-2024-08-06
api_key_env: OPENAI_API_KEY
