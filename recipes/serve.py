"""``python run.py recipe=serve``: ScienceWorld behind AgentGym's env-server API."""

from __future__ import annotations

import math
from pathlib import Path

from omegaconf import DictConfig

from swiftsage.config.run import typed
from swiftsage.env import EnvConfig, open_pool
from swiftsage.errors import ConfigError
from swiftsage.serve.app import make_app
from swiftsage.serve.config import ServeConfig
from swiftsage.serve.worlds import hosting


def serve(cfg: DictConfig, output_dir: Path) -> None:
    """Start ``env.num_workers`` JVMs holding ``serve.max_worlds`` worlds and serve them
    until interrupted (Ctrl-C closes every JVM)."""
    import uvicorn

    env = typed(cfg.env, [EnvConfig], "env")
    settings = typed(cfg.serve, [ServeConfig], "serve")
    if settings.max_worlds < 1 or env.num_workers < 1:
        raise ConfigError(
            f"serve.max_worlds and env.num_workers must be ≥ 1, got {settings.max_worlds} "
            f"and {env.num_workers}"
        )
    per_jvm = math.ceil(settings.max_worlds / env.num_workers)
    print(f"starting {env.num_workers} ScienceWorld JVM(s) for {settings.max_worlds} worlds …")
    with hosting(open_pool(env, worlds_per_jvm=per_jvm), settings) as host:
        guarded = "with a bearer token" if settings.token else "without a token"
        print(f"serving AgentGym's sciworld API on http://{settings.host}:{settings.port} "
              f"({guarded}); Ctrl-C stops it")  # fmt: skip
        app = make_app(host, token=settings.token)
        uvicorn.run(app, host=settings.host, port=settings.port, log_level=settings.log_level)
