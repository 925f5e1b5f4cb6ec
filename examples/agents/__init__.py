"""A tutorial agent (docs/tutorials/add-agent.md)."""
