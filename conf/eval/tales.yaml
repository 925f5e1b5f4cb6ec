# TALES' ScienceWorld setting (microsoft/tale-suite: tales/scienceworld/scienceworld_env.py,
# benchmark.py): every task, one test variation, no simplifications, 100 agent steps.
defaults:
  - test10
  - _self_

name: tales
split: test
# TALES' env plays test_variations[seed % len(test_variations)]; benchmark.py's default
# --game-seed is None, which keeps test_variations[0]: the first test variation per task
# (listed below; another seed s is test variation s mod n: '++eval.episodes={...}').
episodes:
  "1-1": [21]
  "1-2": [21]
  "1-3": [21]
  "1-4": [21]
  "2-1": [405]
  "2-2": [327]
  "2-3": [225]
  "3-1": [15]
  "3-2": [15]
  "3-3": [675]
  "3-4": [450]
  "4-1": [225]
  "4-2": [225]
  "4-3": [225]
  "4-4": [225]
  "5-1": [93]
  "5-2": [93]
  "6-1": [24]
  "6-2": [27]
  "6-3": [27]
  "7-1": [93]
  "7-2": [93]
  "7-3": [93]
  "8-1": [9]
  "8-2": [6]
  "9-1": [126]
  "9-2": [1038]
  "9-3": [120]
  "10-1": [90]
  "10-2": [360]
step_limit: 100      # benchmark.py --nb-steps (default 100): agent steps
limit_moves: false   # TALES loads ScienceWorld with envStepLimit=inf: moves do not count
simplifications: ""  # TALES loads every game with simplificationStr=""
source: "TALES (microsoft/tale-suite), tales/scienceworld/ and benchmark.py defaults"
notes: >-
  Admissible commands are not shown by default (benchmark.py --admissible-commands is off;
  with it, the prompt lists ScienceWorld's valid actions); our agents use the valid list as
  their own design says. TALES' score of a game is its highest score within the 100 steps,
  and an episode that ends early (done, or a fatal −100) is restarted within the same 100
  steps (benchmark.py); this run plays one episode per game, so compare the published
  figures with the Max column, not the Score column. The published ScienceWorld figure is
  the mean of that highest score over the 30 games, in %. The simulator's gold paths reach
  100 within the 100 actions on 26 of the 30 games; those of 9-2 (111 actions), 9-3 (192),
  10-1 (148) and 10-2 (145) stop at 40, 40, 33 and 34 (benchmarks/protocols.py), so the
  gold path played once averages 91.6.
published:
  - {model: "o3 (medium)", score: 93.0, source: "microsoft/tale-suite, its docs folder: website/_includes/table.md, line 16, Scienceworld column"}
  - {model: "claude-3.7-sonnet", score: 72.4, source: "same table, line 52"}
  - {model: "gpt-4o", score: 61.4, source: "same table, line 88"}
  - {model: "Llama-3.1-8B-Instruct", score: 15.7, source: "same table, line 214"}
