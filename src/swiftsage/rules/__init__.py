"""The released SwiftSage code's rules as pure functions of strings and lists.

Each module follows one part of docs/released-code.md (rules and quirk ids cited in the
docstrings), quirks included where they change decisions; the ``original`` presets of the
agents and of Sage's prompts are built from them.
"""
