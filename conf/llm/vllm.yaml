# Any OpenAI-compatible server, e.g. `vllm serve meta-llama/Llama-3.1-8B-Instruct`.
# llm.model=openai/<served model name>, llm.api_base=http://HOST:PORT/v1; a server started
# with --api-key wants llm.api_key_env=<the variable holding it>.
defaults:
  - /schemas/llm/schema@_here_
  - _self_

name: vllm
model: openai/meta-llama/Llama-3.1-8B-Instruct
api_base: http://localhost:8000/v1
timeout_s: 600
