# A ~1 M-parameter T5 built from scratch, with a SentencePiece tokenizer trained on the
# prepared dataset's text: no download, trains on a CPU. For the quickstart and the tests;
# it learns the data's surface patterns, not the paper's results.
defaults:
  - /schemas/model/schema@_here_
  - _self_

name: t5_tiny
backbone:
  _target_: swiftsage.swift.backbone.ScratchT5
  vocab_size: 2000         # SentencePiece pieces (T5's 100 <extra_id_*> come on top)
  d_model: 128
  d_ff: 256
  d_kv: 32
  num_heads: 4
  num_layers: 2
  num_decoder_layers: 2
  feed_forward_proj: relu
  dropout_rate: 0.0        # dropout on the attention map dominates CPU step time
  seed: 0
trainable: true
trained_for: null
max_source_length: 1024
max_target_length: 16
optimizer:
  _target_: torch.optim.AdamW
  _partial_: true
  lr: 1.0e-3               # from scratch: 10x the paper's fine-tuning rate
  eps: 1.0e-6
  weight_decay: 0.0
scheduler:
  _target_: transformers.get_constant_schedule
  _partial_: true
train:
  batch_size: 8
  effective_batch_size: 16
  eval_batch_size: 16
  val_every_n_steps: 50
  group_by_length: true
  num_workers: 0           # the tiny model is faster than worker start-up
  num_threads: 1           # torch CPU threads: next to simulators or other jobs, 2 threads
                           # ran a tiny T5 up to 15x slower than 1 on a 2-core machine
  seed: 0
generation:
  num_beams: 5
  num_return_sequences: 5
  max_new_tokens: 16
  batch_size: 8            # contexts per beam search; on 2 CPU cores batch 8 ran 1.5-2x
                           # the contexts/s of batch 1 (benchmarks/train.py)
runtime: torch
ct2:
  compute_type: default
  intra_threads: 1         # as model.train.num_threads: next to simulators, 1 thread is faster
