# Oracle trajectories and run episodes as chat-format training data (export/ settings).
defaults:
  - /export@_global_.export: default
  - _self_

_target_: recipes.export.export
_partial_: true
