"""Tutorial LLM providers (docs/tutorials/add-llm.md)."""
