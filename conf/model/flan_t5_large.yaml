# Swift as in the paper (appendix B.1): flan-t5-large fine-tuned on the K-window oracle
# data with AdamW (lr 1e-4, eps 1e-6), effective batch 128, constant learning rate, the best
# checkpoint by dev loss; sources <= 1024 tokens, targets <= 16; 5 beams, 5 candidates.
defaults:
  - /schemas/model/schema@_here_
  - _self_

name: flan_t5_large
backbone:
  _target_: swiftsage.swift.backbone.Pretrained
  name_or_path: google/flan-t5-large
trainable: true
trained_for: null          # {format, k} of a released checkpoint; null: trained here on data.*
max_source_length: 1024    # tokens; longer inputs are truncated (and counted) in training and inference
max_target_length: 16
optimizer:
  _target_: torch.optim.AdamW
  _partial_: true
  lr: 1.0e-4
  eps: 1.0e-6
  weight_decay: 0.0
scheduler:                 # stepped every optimizer step; null: none
  _target_: transformers.get_constant_schedule
  _partial_: true
train:
  batch_size: 8            # per device; gradient accumulation makes up effective_batch_size
  effective_batch_size: 128
  eval_batch_size: 16
  val_every_n_steps: 100   # optimizer steps between dev-loss evaluations (and checkpoints)
  group_by_length: true    # batches of similar length: much less padding
  num_workers: 2           # data-loading processes
  num_threads: null        # torch CPU threads (null: torch's choice); 1 is often much faster
                           # when other processes (simulators, jobs) share the cores
  seed: 0
generation:
  num_beams: 5
  num_return_sequences: 5  # candidates per context (propose's default k)
  max_new_tokens: 16
  batch_size: 16           # contexts per beam search
runtime: torch             # propose's engine: torch, or ctranslate2 (a converted copy of
                           # the same weights, converted once per compute type; see docs)
ct2:
  compute_type: default    # default (float32 as converted), int8, int8_float16, float16, float32
  intra_threads: 0         # CTranslate2's threads per beam search (0: its choice)
