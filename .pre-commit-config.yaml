# The checks `make lint` and `make typecheck` run, with the versions pinned in .venv
# (`make install`). Enable: `pip install pre-commit && pre-commit install`.
repos:
  - repo: local
    hooks:
      - id: ruff-check
        name: ruff check
        entry: .venv/bin/ruff check
        language: system
        types: [python]
        files: ^(src|recipes|tests|benchmarks|examples)/|^run\.py$
      - id: ruff-format
        name: ruff format --check
        entry: .venv/bin/ruff format --check
        language: system
        types: [python]
        files: ^(src|recipes|tests|benchmarks|examples)/|^run\.py$
      - id: mypy
        name: mypy (src/)
        entry: .venv/bin/mypy
        language: system
        types: [python]
        files: ^src/
        pass_filenames: false  # the whole of src/, as in CI
