# ScienceWorld workers (one JVM each) and the episode settings used for evaluation.
defaults:
  - schema
  - _self_

num_workers: 2            # JVMs side by side (each ~1 GB with the heap cap below)
worlds_per_jvm: 1         # evaluation: worlds per JVM, so episodes in flight =
                          # num_workers x worlds_per_jvm (LLM-bound agents: 4-8;
                          # docs/concurrency.md#worlds-per-jvm)
# a 1 GB heap (uncapped it grows to 2-4.6 GB per JVM); one GC thread and C2-only JIT
# leave the other core to the other worker (measured: docs/benchmarks.md#collect)
java_opts: ["-Xmx1g", "-XX:+UseParallelGC", "-XX:ParallelGCThreads=1",
            "-XX:-TieredCompilation", "-XX:CICompilerCount=2"]
quiet: true               # drop the simulator's ~75 KB/step of debug printing
deterministic: true       # same world and gold path on every load of a variation
max_attempts: 3           # runs of a job when its JVM dies
start_timeout_s: 120
simplifications: easy     # the paper's evaluation setting (docs/environment.md#sessions)
step_limit: 300           # moves per episode before it ends
resolve_ambiguity: true   # answer "Ambiguous request" prompts with option 0
