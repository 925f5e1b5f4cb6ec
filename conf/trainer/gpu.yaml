# lightning.Trainer on one GPU, bf16 mixed precision (full precision on GPUs without bf16;
# T5 overflows in fp16).
defaults:
  - cpu
  - _self_

accelerator: gpu
devices: 1
precision: bf16-mixed
