# The trajectory explorer (explorer.html beside every run's results.md, and an index from
# recipe=report): its failure-tag rules and module colours. Not part of a run's identity.
defaults:
  - /schemas/explorer/schema@_here_
  - _self_

name: default
enabled: true                # write explorer.html after every evaluation run
loop_max_period: 2           # loops are cycles of 1..N executed actions ...
loop_min_repeats: 3          # ... played this many times in a row, each repeat with no reward
invalid_streak: 3            # this many rejected actions in a row
invalid_phrases:             # an observation containing one of these: the action was rejected
  - "No known action matches that input."
budget_phrases: ["BudgetExceeded", "budget"]   # in an error or end reason: a budget stop
module_colours:              # the step table's colour band; other modules get a palette colour
  swift: "#2563eb"
  sage: "#ea580c"
  oracle: "#16a34a"
