# recipe=export: episodes as chat-format training data (docs/interfaces.md, Export).
defaults:
  - /schemas/export/schema@_here_
  - _self_

name: default
formats: [fastchat, agenttraj, openai]  # FastChat/ETO, AgentGym AgentTraj, OpenAI messages
oracle: true      # the gold replays of data/'s trajectory store (data.tasks; data=tiny for
                  # a small one); `recipe=prepare` with the same data/ collects them
runs: []          # run folders to add, e.g. [outputs/runs/oracle/<hash>] (or oracle/<hash>,
                  # under <outputs>/runs); their finished episodes, the reported trial's steps
splits: [train, dev, test]  # which splits to write; each episode's split is the simulator's
out: null         # where to write; null: the recipe's output folder
