# swiftsage's root config: a recipe and the parts it uses. Experiments
# (conf/experiment/*.yaml, `+experiment=NAME`) override these defaults.
defaults:
  - _self_
  - recipe: prepare
  - env: scienceworld
  - data: paper
  - model: flan_t5_large   # Swift's network (model=t5_tiny trains offline on a CPU)
  - trainer: gpu           # trainer=cpu on machines without a GPU
  - logger: wandb          # offline unless logger.mode=online
  - llm: gpt4              # Sage's LLM (llm=smollm2_local runs offline, no key)
  - prompt: sage_paper     # Sage's prompt templates (versioned)
  - agent: swiftsage       # who plays: swiftsage, swift_only, oracle, random, baselines
  - eval: test10           # which episodes: the paper's 270 test episodes
  - switch: paper          # when SwiftSage hands over from Swift to Sage
  - explorer: default      # explorer.html: failure-tag rules, module colours

paths:
  # artifacts are named by a hash of the config that made them and reused across runs
  artifacts: ${oc.env:SWIFTSAGE_ARTIFACTS,artifacts}
  outputs: ${oc.env:SWIFTSAGE_OUTPUTS,outputs}

force: false      # redo a step even when its artifact already exists
progress: true    # progress bars on long work
preflight:
  check_keys: true  # one 1-token call per paid LLM before the first stage (a rejected key fails then)

hydra:
  help:   # python run.py --help: swiftsage's groups, experiments and common overrides
    app_name: swiftsage
    template: ${swiftsage_help:}
  callbacks:
    sweep_summary:   # a multirun writes sweep.md / sweep.png (and a W&B run) at its folder
      _target_: swiftsage.evaluate.results.sweep.SweepSummary
    stage_times:     # … and prints the wall time of every job's stages (stages.md)
      _target_: recipes.stages.StageSummary
  run:
    dir: ${paths.outputs}/${hydra:runtime.choices.recipe}/${now:%Y-%m-%d_%H-%M-%S}
  sweep:
    dir: ${paths.outputs}/multirun/${hydra.runtime.choices.recipe}
    subdir: ${hydra.job.override_dirname}
  job:
    config:
      override_dirname:
        exclude_keys: [paths.artifacts, paths.outputs, progress, force, preflight.check_keys,
                       recipe.dry_run]
