"""Swift learns from Sage: rounds of play → harvest → fine-tune → evaluate (``recipe=improve``).

Each round plays the agent on training variations, turns the steps worth imitating into
Swift examples (the contexts Swift itself saw: a DAgger-style aggregate over Swift's own
state distribution), fine-tunes Swift on the oracle data mixed with them, and evaluates
the new Swift inside the same agent.
"""
