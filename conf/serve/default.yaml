# `recipe=serve`: ScienceWorld behind AgentGym's `agentenv-sciworld` HTTP API, on our
# deterministic worlds (env/: env.num_workers JVMs, the worlds spread over them).
defaults:
  - /schemas/serve/schema@_here_
  - _self_

host: 127.0.0.1        # this machine only; 0.0.0.0 exposes the worlds to the network
port: 36001            # the port AgentGym's README starts its sciworld server on
# a bearer token every request must carry (`Authorization: Bearer …`); null: none. Read
# from the environment so that it stays out of the saved config and the logs.
token: ${oc.env:SWIFTSAGE_SERVE_TOKEN,null}
max_worlds: 16         # open worlds at most (POST /create answers 429 beyond)
idle_timeout_s: 600    # a world not called for this long is closed
step_limit: 100        # moves per episode: ScienceWorld's default envStepLimit, which
                       # AgentGym's server keeps (its reset's `look around` is a move)
simplifications: ""    # AgentGym loads every item without simplifications
resolve_ambiguity: false  # AgentGym passes "Ambiguous request" prompts to the agent
log_level: warning     # uvicorn's (info also logs every request line)
