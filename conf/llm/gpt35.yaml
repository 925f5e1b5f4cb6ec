# GPT-3.5-turbo, the paper's "ChatGPT" runs (appendix, Table 6). Key: OPENAI_API_KEY.
defaults:
  - /schemas/llm/schema@_here_
  - _self_

name: gpt35
model: gpt-3.5-turbo
api_key_env: OPENAI_API_KEY
context_tokens: 4096
