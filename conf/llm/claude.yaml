# Anthropic Claude (a pinned snapshot). Key: ANTHROPIC_API_KEY.
defaults:
  - /schemas/llm/schema@_here_
  - _self_

name: claude
model: anthropic/claude-sonnet-4-5-20250929
api_key_env: ANTHROPIC_API_KEY
