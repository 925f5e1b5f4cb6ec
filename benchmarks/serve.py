"""The env server's cost: steps/s and latency over HTTP vs the same steps in-process.

    python benchmarks/serve.py [--clients 1 8 32] [--steps 40] [--workers 2]

Starts ``env.num_workers`` JVMs (``--workers``) holding as many worlds as the most
clients, as ``recipe=serve`` does, and serves them on 127.0.0.1. For each client count N,
N clients each reset one world to an AgentGym item (4-2 and 7-1 variations, alternating)
and take ``--steps`` steps (a fixed cycle of cheap actions; a reset when an episode ends):

- **HTTP**: N concurrent ``httpx.AsyncClient`` clients against the server (AgentGym's
  requests: ``POST /reset``, ``POST /step``);
- **in-process**: the same resets and steps through the same world host, awaited directly
  (no HTTP, no JSON), N at a time.

It prints steps per second and the p50/p99 latency of one step for both.
"""

from __future__ import annotations

import argparse
import asyncio
import math
import threading
import time
from dataclasses import replace

import httpx
import uvicorn

from common import compose_config
from swiftsage.config.run import typed
from swiftsage.env import EnvConfig, open_pool
from swiftsage.env.agentgym import agentgym_index
from swiftsage.serve.app import make_app
from swiftsage.serve.config import ServeConfig
from swiftsage.serve.worlds import WorldHost, hosting

ITEMS = (agentgym_index("4-2", 0), agentgym_index("7-1", 0))
ACTIONS = ("look around", "inventory", "look at agent", "open door to kitchen")


def _percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, math.ceil(q * len(ordered)) - 1)]


async def _client_http(http: httpx.AsyncClient, n: int, steps: int, out: list[float]) -> None:
    world = (await http.post("/create")).json()["id"]
    item = ITEMS[n % len(ITEMS)]
    await http.post("/reset", json={"id": world, "data_idx": item})
    for i in range(steps):
        start = time.perf_counter()
        answer = (await http.post("/step", json={"id": world, "action": ACTIONS[i % 4]})).json()
        out.append(time.perf_counter() - start)
        if answer["done"]:
            await http.post("/reset", json={"id": world, "data_idx": item})
    await http.post("/close", json={"id": world})


async def _client_direct(host: WorldHost, n: int, steps: int, out: list[float]) -> None:
    world = host.create().id
    item = ITEMS[n % len(ITEMS)]
    await host.reset(world, item)
    for i in range(steps):
        start = time.perf_counter()
        answer = await host.step(world, ACTIONS[i % 4])
        out.append(time.perf_counter() - start)
        if answer["done"]:
            await host.reset(world, item)
    host.close_world(world)


async def _measure(make_client, clients: int, steps: int) -> tuple[float, float, float]:
    latencies: list[float] = []
    start = time.perf_counter()
    await asyncio.gather(*(make_client(n, steps, latencies) for n in range(clients)))
    wall = time.perf_counter() - start
    return len(latencies) / wall, _percentile(latencies, 0.5), _percentile(latencies, 0.99)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--clients", type=int, nargs="+", default=[1, 8, 32])
    parser.add_argument("--steps", type=int, default=40, help="steps per client")
    parser.add_argument("--workers", type=int, default=None, help="JVMs (env.num_workers)")
    args = parser.parse_args()
    cfg = compose_config("recipe=serve")
    env = typed(cfg.env, [EnvConfig], "env")
    workers = args.workers or env.num_workers
    most = max(args.clients)
    settings = replace(typed(cfg.serve, [ServeConfig], "serve"), max_worlds=most)
    per_jvm = math.ceil(most / workers)
    with hosting(open_pool(env, workers=workers, worlds_per_jvm=per_jvm), settings) as host:
        server = uvicorn.Server(uvicorn.Config(make_app(host), host="127.0.0.1", port=0,
                                               log_level="error"))  # fmt: skip
        thread = threading.Thread(target=server.run, daemon=True)
        thread.start()
        while not server.started:
            time.sleep(0.05)
        port = server.servers[0].sockets[0].getsockname()[1]
        print(f"{workers} JVM(s), {per_jvm} worlds each; {args.steps} steps per client\n")
        print("| clients | HTTP steps/s | HTTP p50 ms | HTTP p99 ms | in-process steps/s "
              "| in-process p50 ms | in-process p99 ms |")  # fmt: skip
        print("|---:|---:|---:|---:|---:|---:|---:|")
        for clients in args.clients:
            direct = asyncio.run(_measure(lambda n, s, o: _client_direct(host, n, s, o),
                                          clients, args.steps))  # fmt: skip

            async def over_http(clients: int = clients) -> tuple[float, float, float]:
                limits = httpx.Limits(max_connections=clients)
                async with httpx.AsyncClient(base_url=f"http://127.0.0.1:{port}", limits=limits,
                                             timeout=600) as http:  # fmt: skip
                    return await _measure(lambda n, s, o: _client_http(http, n, s, o),
                                          clients, args.steps)  # fmt: skip

            web = asyncio.run(over_http())
            cells = [f"{rate:.1f} | {1000 * p50:.1f} | {1000 * p99:.1f}"
                     for rate, p50, p99 in (web, direct)]  # fmt: skip
            print(f"| {clients} | {' | '.join(cells)} |")
        server.should_exit = True
        thread.join(timeout=10)


if __name__ == "__main__":
    main()
