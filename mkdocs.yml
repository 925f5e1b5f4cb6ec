site_name: swiftsage
site_description: SwiftSage (Lin et al., NeurIPS 2023) on ScienceWorld, reproduced and extended with Hydra configs.
docs_dir: docs
site_dir: site
strict: true

theme:
  name: material
  font: false            # no web fonts: the site reads offline
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.highlight

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - "The quickstart, stage by stage": quickstart.md
  - "The first day: plans, checks, errors": first-run.md
  - Guide:
      - Data preparation and the v4 format: data.md
      - The ScienceWorld layer and validity: environment.md
      - "Swift: training and the released checkpoint": swift.md
      - "Swift's runtimes: torch and CTranslate2": swift-runtime.md
      - "Sage: planning and grounding": sage.md
      - LLMs, keys, cache, budget and rate limits: llm.md
      - Agents and experiments: agents.md
      - Baselines: baselines.md
      - Switch rules: switch.md
      - Evaluation protocols and metrics: evaluation.md
      - Concurrency, sharding and SLURM: concurrency.md
      - The trajectory explorer: explorer.md
      - "Swift learns from Sage: recipe=improve": improve.md
      - Bundles and verification: bundles.md
      - "Interfaces: Gymnasium, human play, chat data": interfaces.md
      - Other harnesses' protocols and the env server: serve-and-protocols.md
  - Tutorials:
      - Add an agent: tutorials/add-agent.md
      - Add an LLM provider or local server: tutorials/add-llm.md
      - Add a protocol: tutorials/add-protocol.md
      - Run a sweep on SLURM: tutorials/slurm-sweep.md
      - Reproduce a paper row: tutorials/reproduce-row.md
  - Reference:
      - The released code: released-code.md
      - The released code, side by side: released-diff.md
      - Architecture: architecture.md
      - Benchmarks: benchmarks.md
      - Testing and checks: testing.md
      - API:
          - Overview: api/index.md
          - Environment: api/env.md
          - Swift: api/swift.md
          - LLM backend: api/llm.md
          - Agents: api/agents.md
          - Runner and records: api/evaluate.md
          - Config schemas: api/config.md

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.details
  - pymdownx.highlight
  - pymdownx.inlinehilite
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
  - pymdownx.superfences:
      custom_fences:
        - name: mermaid
          class: mermaid
          format: !!python/name:pymdownx.superfences.fence_code_format

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            members_order: source
            docstring_style: google
            show_if_no_docstring: false
            filters: ["!^_"]
            heading_level: 2
