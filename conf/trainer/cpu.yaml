# lightning.Trainer on the CPU. bf16-mixed was slower than fp32 for small T5s on the
# machines we measured; try trainer.precision=bf16-mixed on CPUs with AMX.
_target_: lightning.Trainer
accelerator: cpu
devices: 1
precision: 32-true
max_steps: 500             # optimizer steps (the paper's best checkpoint is step 500)
gradient_clip_val: 1.0
log_every_n_steps: 10
num_sanity_val_steps: 0
enable_progress_bar: ${progress}
enable_model_summary: false
