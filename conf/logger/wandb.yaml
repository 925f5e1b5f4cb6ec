# Weights & Biases. Offline by default (files under the run's output folder, `wandb sync`
# uploads them later); logger.mode=online needs `wandb login`; disabled writes nothing.
_target_: lightning.pytorch.loggers.WandbLogger
project: swiftsage
group: null
tags: [swift]
mode: ${oc.env:WANDB_MODE,offline}   # online | offline | disabled
upload_best: false        # true: log the exported best checkpoint as a W&B model artifact
