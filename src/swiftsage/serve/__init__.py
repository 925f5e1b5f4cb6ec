"""ScienceWorld over HTTP: AgentGym's ``agentenv-sciworld`` API on our deterministic worlds."""
