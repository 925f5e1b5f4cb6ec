# When SwiftSage switches from Swift to Sage (paper §3.4 and appendix B.3).
defaults:
  - /schemas/switch/schema@_here_
  - _self_

name: paper
policy: paper              # the paper's rules below (original: the released code's, switch=original)
agent_class: swiftsage.agents.swiftsage.SwiftSageAgent   # the loop that follows these rules
validity: accepted         # an action is valid when the simulator's parser accepts it
stuck_window: 5            # the last 5 rewards sum to 0: stuck
max_buffer_failures: 2     # 2 consecutive invalid/exception actions end a Sage buffer
critical_prefixes: ["focus on"]   # Swift may not take these before Sage has run
# unless (an option of this project, off in every preset) its beam gives the action at
# least this probability, e.g. 0.9 (docs/switch.md#critical-confidence)
critical_confidence: null
exception_phrases:         # an observation containing any of these is an exception
  - "No known action matches that input."
  - "can't"
  - "cannot"
  - "doesn't"
  - "does not"
  - "not"
  - "Unknown action"
  - "not possible"
  - "no such"
