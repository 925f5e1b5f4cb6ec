# lightning.Trainer on every GPU of the machine with DistributedDataParallel; gradient
# accumulation shrinks so the effective batch stays model.train.effective_batch_size.
defaults:
  - gpu
  - _self_

devices: -1
strategy: ddp
