# Swift on flan-t5-base: the paper's recipe on a smaller backbone.
defaults:
  - flan_t5_large
  - _self_

name: flan_t5_base
backbone:
  name_or_path: google/flan-t5-base
