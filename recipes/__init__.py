"""Recipes: plain functions of ``(cfg, output_dir)`` that ``run.py`` calls by config."""
