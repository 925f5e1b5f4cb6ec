# A local model served by Ollama (`ollama serve`, `ollama pull llama3.1:8b`). No key.
# Pick another model with llm.model=ollama_chat/<name>, another host with llm.api_base=...
defaults:
  - /schemas/llm/schema@_here_
  - _self_

name: ollama
model: ollama_chat/llama3.1:8b
api_base: http://localhost:11434
timeout_s: 600
