# @package llm.custom_provider.runtime
# The local GGUF dequantised to fp32 by transformers and decoded by its generate (slower;
# the reference the CTranslate2 runtime is checked against).
defaults:
  - /schemas/llm/runtime/transformers_schema@_here_
  - _self_

_target_: swiftsage.llm.local_torch.TransformersRuntime
threads: 2      # torch threads while generating (null: the process's setting)
