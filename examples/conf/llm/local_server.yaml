# A model served on this machine by any OpenAI-compatible server (vLLM, llama.cpp's
# llama-server, LM Studio, a LiteLLM proxy): `openai/<served name>` at its /v1 address.
defaults:
  - schema
  - _self_

name: local_server
model: openai/my-model         # the name the server serves
api_base: http://127.0.0.1:8000/v1
api_key_env: null              # a server started with an API key: the variable holding it
timeout_s: 600                 # local models can be slow
context_tokens: 8192
rate_limit:
  max_in_flight: 4             # what the server batches well
