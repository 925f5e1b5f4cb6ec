# GPT-4, the paper's Sage LLM (its 2023 snapshot). Key: OPENAI_API_KEY.
defaults:
  - /schemas/llm/schema@_here_
  - _self_

name: gpt4
model: gpt-4-0613
api_key_env: OPENAI_API_KEY
context_tokens: 8192
