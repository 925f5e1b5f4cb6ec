"""What the tests share: the scripted LLM server, episode starters, shipped configs, tiers."""
