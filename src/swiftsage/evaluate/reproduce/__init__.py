"""Reproducing a run: its provenance, a self-contained bundle, and the bundle's replay."""
