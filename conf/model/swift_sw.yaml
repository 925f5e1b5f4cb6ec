# The released Swift checkpoint (flan-t5-large fine-tuned by the paper's authors), for
# evaluation only. It reads the v4 format with K = 10, which data= must match.
defaults:
  - flan_t5_large
  - _self_

name: swift_sw
backbone:
  name_or_path: yuchenlin/swift_sw
trainable: false
trained_for:
  format: v4
  k: 10
