# @package llm.custom_provider.runtime
# The local GGUF converted once to CTranslate2 (under paths.artifacts/llm_local, named by the
# file's content), then decoded there: 2–3x transformers' speed on two cores at int8.
defaults:
  - /schemas/llm/runtime/ctranslate2_schema@_here_
  - _self_

_target_: swiftsage.llm.local_ct2.CTranslate2Runtime
compute_type: int8   # float32 writes the same tokens as llm/runtime=transformers
threads: 2           # CTranslate2 threads while generating (0: every core)
