"""Evaluation: agents × test variations, parallel and resumable, with results and plots."""
