# ETO's ScienceWorld test protocol (Song et al., 2024, "Trial and Error"; its repository's
# eval_agent/data/sciworld lists): 211 (task, variation) pairs over 24 tasks, ScienceWorld's
# `easy` simplification and a step limit per task. Task names are converted to paper ids.
defaults:
  - test10
  - _self_

name: eto_test
split: test
source: "ETO (Song et al., 2024), eval_agent/data/sciworld test list and max_steps"
limit_moves: false   # ETO's max_steps bound the agent's turns
notes: >-
  ETO's lists leave out 2-3, 9-x and 10-x, and its step limits (10 to 120) are shorter
  than some gold paths. Its repository lists these 211 test pairs (and 194 dev pairs);
  no list or count of 241 test items is in it.
episodes:
  "1-1": [21, 22, 23, 24, 25, 26, 27, 28, 29]
  "1-2": [21, 22, 23, 24, 25, 26, 27, 28, 29]
  "1-3": [21, 22, 23, 24, 25, 26, 27, 28, 29]
  "1-4": [21, 22, 23, 24, 25, 26, 27, 28, 29]
  "2-1": [405, 406, 407, 408, 409, 410, 411, 412, 413, 414]
  "2-2": [327, 328, 329, 330, 331, 332, 333, 334, 335, 336]
  "3-1": [15, 16, 17, 18, 19]
  "3-2": [15, 16, 17, 18, 19]
  "3-3": [675, 676, 677, 678, 679, 680, 681, 682, 683, 684]
  "3-4": [450, 451, 452, 453, 454, 455, 456, 457, 458, 459]
  "4-1": [225, 226, 227, 228, 229, 230, 231, 232, 233, 234]
  "4-2": [225, 226, 227, 228, 229, 230, 231, 232, 233, 234]
  "4-3": [225, 226, 227, 228, 229, 230, 231, 232, 233, 234]
  "4-4": [225, 226, 227, 228, 229, 230, 231, 232, 233, 234]
  "5-1": [93, 94, 95, 96, 97, 98, 99, 100, 101, 102]
  "5-2": [93, 94, 95, 96, 97, 98, 99, 100, 101, 102]
  "6-1": [24, 25, 26, 27, 28, 29, 30, 31]
  "6-2": [27, 28, 29, 30, 31, 32, 33, 34, 35]
  "6-3": [27, 28, 29, 30, 31, 32, 33, 34, 35]
  "7-1": [93, 94, 95, 96, 97, 98, 99, 100, 101, 102]
  "7-2": [93, 94, 95, 96, 97, 98, 99, 100, 101, 102]
  "7-3": [93, 94, 95, 96, 97, 98, 99, 100, 101, 102]
  "8-1": [9, 10, 11, 12, 13]
  "8-2": [6, 7, 8, 9]
step_limits:    # ETO's max_steps per task: agent actions, not simulator moves
  "1-1": 100
  "1-2": 80
  "1-3": 80
  "1-4": 80
  "2-1": 30
  "2-2": 120
  "3-1": 20
  "3-2": 30
  "3-3": 30
  "3-4": 30
  "4-1": 15
  "4-2": 15
  "4-3": 15
  "4-4": 15
  "5-1": 30
  "5-2": 60
  "6-1": 60
  "6-2": 15
  "6-3": 30
  "7-1": 10
  "7-2": 10
  "7-3": 12
  "8-1": 30
  "8-2": 30
