"""``recipe=serve``: AgentGym's sciworld API over real HTTP, on real ScienceWorld JVMs.

One server (2 JVMs, 2 worlds each) serves the module: concurrent worlds, the visual
step, refused requests, idle closing, the token, and a JVM killed under load.
"""

from __future__ import annotations

import contextlib
import socket
import threading
import time
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from contextlib import contextmanager
from dataclasses import replace

import httpx
import psutil
import pytest
import uvicorn
from fastapi import FastAPI

from helpers.shipped import compose_config
from swiftsage.config.run import typed
from swiftsage.env import EnvConfig, open_pool
from swiftsage.env.agentgym import (
    AGENTGYM_SKIPPED,
    SCIENCEWORLD_VARIATIONS,
    agentgym_index,
    agentgym_item,
    agentgym_items,
)
from swiftsage.serve.app import make_app
from swiftsage.serve.config import ServeConfig
from swiftsage.serve.worlds import WorldHost, hosting
from swiftsage.tasks import TASKS

pytestmark = pytest.mark.integration

RESET_KEYS = {"task_name", "var_num", "task_description", "observation", "reward", "score",
              "deleted", "done"}  # fmt: skip
STEP_KEYS = {"observation", "reward", "score", "done"}
VISUAL_KEYS = {"info", "object_tree", "inventory", "moves"}  # /step_visual's, beyond STEP_KEYS
SCIENCEWORLD_INFO_KEYS = {"moves", "score", "reward", "look", "inv", "taskDesc", "valid",
                          "variationIdx", "taskName", "simplificationStr"}  # fmt: skip
ACTIONS = ["look around", "open door to kitchen", "go to kitchen", "inventory"]
ITEMS = (3236, 4240)  # 4-2 and 7-1 variation 0: small worlds


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


@contextmanager
def _served(app: FastAPI) -> Iterator[str]:
    """``app`` on a real socket, in a thread; its base URL."""
    port = _free_port()
    server = uvicorn.Server(uvicorn.Config(app, host="127.0.0.1", port=port, log_level="error"))
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    while not server.started:
        if not thread.is_alive():
            raise RuntimeError("the test server did not start")
        time.sleep(0.02)
    try:
        yield f"http://127.0.0.1:{port}"
    finally:
        server.should_exit = True
        thread.join(timeout=10)


@pytest.fixture(scope="module")
def host() -> Iterator[WorldHost]:
    cfg = compose_config("recipe=serve")
    settings = replace(typed(cfg.serve, [ServeConfig], "serve"), max_worlds=4)
    env = typed(cfg.env, [EnvConfig], "env")
    with hosting(open_pool(env, workers=2, worlds_per_jvm=2), settings) as world_host:
        yield world_host


@pytest.fixture(scope="module")
def url(host) -> Iterator[str]:
    with _served(make_app(host)) as base:
        yield base


@pytest.fixture
def client(url, host) -> Iterator[httpx.Client]:
    with httpx.Client(base_url=url, timeout=120) as http:
        yield http
    for world_id in list(host.worlds):  # every test starts with no open world
        host.close_world(world_id)


def _wait_dead(process: psutil.Process) -> None:
    """Until ``process`` is gone or a zombie (its parent, the worker, reaps it later)."""
    deadline = time.monotonic() + 30
    with contextlib.suppress(psutil.NoSuchProcess):
        while process.status() != psutil.STATUS_ZOMBIE and time.monotonic() < deadline:
            time.sleep(0.01)


def _play(url: str, world_id: int, data_idx: int) -> list[dict]:
    """AgentGym's client: reset to ``data_idx``, then step ``ACTIONS``."""
    with httpx.Client(base_url=url, timeout=120) as http:
        answers = [http.post("/reset", json={"id": world_id, "data_idx": data_idx}).json()]
        for action in ACTIONS:
            answers.append(http.post("/step", json={"id": world_id, "action": action}).json())
    return answers


def test_concurrent_worlds_answer_agentgyms_fields_and_replay_identically(client, url, host):
    with ThreadPoolExecutor(4) as threads:
        ids = list(threads.map(lambda _: client.post("/create").json()["id"], range(4)))
        assert client.post("/create").status_code == 429  # the cap: 4 open worlds
        items = [ITEMS[0], ITEMS[0], ITEMS[1], ITEMS[1]]  # each item twice, on two JVMs
        played = list(threads.map(lambda p: _play(url, *p), zip(ids, items, strict=True)))
    for answers in played:
        assert set(answers[0]) == RESET_KEYS and all(set(a) == STEP_KEYS for a in answers[1:])
    for first, second in zip(played[::2], played[1::2], strict=True):
        assert first == second  # deterministic worlds, whichever JVM holds them
    task, variation = agentgym_item(ITEMS[1])
    assert (played[2][0]["task_name"], played[2][0]["var_num"]) == (task.sw_name, variation)
    assert played[0][0]["observation"].startswith("This room is called the")
    world = ids[0]
    assert client.get("/observation", params={"id": world}).json() == played[0][-1]["observation"]
    detail = client.get("/detail", params={"id": world}).json()
    assert detail["task_name"] == "find-non-living-thing"
    hint = client.get("/action_hint", params={"id": world}).json()
    assert "open OBJ" in hint["possible_actions"] and "agent" in hint["possible_objects"]
    assert "Completed keys" in client.get("/goals", params={"id": world}).json()["goals"]
    assert client.post("/close", json={"id": world}).json() is True


def test_step_visual_passes_on_scienceworlds_step_info_and_detail_keeps_it(client):
    world = client.post("/create").json()["id"]
    client.post("/reset", json={"id": world, "data_idx": ITEMS[0]})
    assert "moves" not in client.get("/detail", params={"id": world}).json()
    text = "Thought:\nI look first.\n\nAction:\nlook around</s>"  # an LLM turn, as sent
    answer = client.post("/step_visual", json={"id": world, "action": text}).json()
    assert set(answer) == STEP_KEYS | VISUAL_KEYS and set(answer["info"]) == SCIENCEWORLD_INFO_KEYS
    info = answer["info"]
    task, variation = agentgym_item(ITEMS[0])
    assert (info["taskName"], info["variationIdx"], info["simplificationStr"]) == (
        task.sw_name,
        variation,
        "",
    )
    assert (
        info["taskDesc"]
        == "Task Description:\n"
        + client.get("/task_description", params={"id": world}).json()["task_description"]
    )
    assert info["look"].startswith("This room is called the hallway")
    assert info["inv"] == answer["inventory"] and "look around" in info["valid"]
    assert (info["moves"], info["score"], info["reward"]) == (answer["moves"], 0, 0)
    detail = client.get("/detail", params={"id": world}).json()
    assert set(detail) == RESET_KEYS | VISUAL_KEYS and detail["info"] == info
    step = client.post("/step", json={"id": world, "action": "inventory"}).json()
    assert set(step) == STEP_KEYS  # a plain step updates only its own four keys, as AgentGym's
    after = client.get("/detail", params={"id": world}).json()
    assert after["observation"] == step["observation"] and after["info"] == info


def test_bad_requests_get_a_4xx_with_one_line_and_the_worlds_go_on(client):
    world = client.post("/create").json()["id"]
    before_reset = client.post("/step", json={"id": world, "action": "look around"})
    assert before_reset.status_code == 409 and "POST /reset first" in before_reset.json()["error"]
    client.post("/reset", json={"id": world, "data_idx": ITEMS[0]})
    bad = [
        ("/step", {"id": 999, "action": "look around"}, 404, "not valid"),
        ("/step", {"id": world}, 422, "body.action: Field required"),
        ("/step", {"id": world, "action": 5}, 422, "body.action"),
        ("/step", {"id": world, "action": "x" * 5000}, 422, "at most 1000 characters"),
        ("/step", [1, 2], 422, "body"),
        ("/reset", {"id": "a", "data_idx": 1}, 422, "body.id: Input should be a valid integer"),
        ("/reset", {"id": world, "data_idx": 10**7}, 422, "outside AgentGym's ScienceWorld items"),
        ("/reset", {"id": world, "data_idx": -1}, 422, "outside"),
        ("/close", {}, 422, "body.id: Field required"),
    ]
    for path, body, status, message in bad:
        answer = client.post(path, json=body)
        assert (answer.status_code, answer.headers["content-type"]) == (status, "application/json")
        assert message in answer.json()["error"] and "\n" not in answer.json()["error"]
    broken = client.post(
        "/step", content=b'{"id": 0,', headers={"content-type": "application/json"}
    )
    assert broken.status_code == 422 and "not valid JSON" in broken.json()["error"]
    assert client.get("/observation").status_code == 422  # no ?id=
    assert client.get("/observation", params={"id": "x"}).status_code == 422
    step = client.post("/step", json={"id": world, "action": "look around"})
    assert step.status_code == 200 and step.json()["observation"].startswith("This room")
    client.post("/close", json={"id": world})
    gone = client.post("/step", json={"id": world, "action": "look around"})
    assert gone.status_code == 410 and "has been closed" in gone.json()["error"]


def test_idle_worlds_are_closed_and_say_so(client, host):
    world = client.post("/create").json()["id"]
    assert host.close_idle() == []
    assert host.close_idle(now=time.monotonic() + host.settings.idle_timeout_s + 1) == [world]
    answer = client.get("/observation", params={"id": world})
    assert answer.status_code == 410 and "without a call" in answer.json()["error"]


def test_a_token_guards_every_endpoint(host):
    with _served(make_app(host, token="s3cret")) as base, httpx.Client(base_url=base) as http:
        assert http.get("/").status_code == 401
        assert http.post("/create", headers={"Authorization": "Bearer wrong"}).status_code == 401
        made = http.post("/create", headers={"Authorization": "Bearer s3cret"})
        assert made.status_code == 200
    host.close_world(made.json()["id"])


def test_a_killed_jvm_fails_its_worlds_only_and_they_reset(client, url, host):
    ids = [client.post("/create").json()["id"] for _ in range(4)]
    for world in ids:
        client.post("/reset", json={"id": world, "data_idx": ITEMS[world % 2]})
    first_jvm = set(host.slots_of_jvm(0))
    hit = [w for w in ids if host.worlds[w].slot in first_jvm]
    spared = [w for w in ids if w not in hit]
    stepped = threading.Barrier(len(ids) + 1)
    killed = threading.Event()

    def load(world: int) -> list[int]:
        statuses = []
        with httpx.Client(base_url=url, timeout=120) as http:
            for n in range(4):
                if n == 1:
                    stepped.wait()
                    killed.wait()
                answer = http.post("/step", json={"id": world, "action": "look around"})
                statuses.append(answer.status_code)
        return statuses

    with ThreadPoolExecutor(len(ids)) as threads:
        running = [threads.submit(load, world) for world in ids]
        stepped.wait()  # every world stepped once; kill the first JVM, then all step on
        jvm = next(p for p in psutil.Process(host.calls.pool._workers[0].process.pid).children()
                   if "java" in p.name())  # fmt: skip
        jvm.kill()
        _wait_dead(jvm)
        killed.set()
        statuses = dict(zip(ids, (f.result() for f in running), strict=True))
    for world in hit:
        assert statuses[world][0] == 200, (statuses, hit, spared) and set(statuses[world][1:]) == {
            409,
            503,
        }
        assert statuses[world][1] == 503  # the step that found its JVM gone
    for world in spared:
        assert statuses[world] == [200] * 4, (statuses, hit, spared)
    lost = client.post("/step", json={"id": hit[0], "action": "look around"})
    assert lost.status_code == 409 and "reset it" in lost.json()["error"]
    assert client.post("/reset", json={"id": hit[0], "data_idx": ITEMS[0]}).status_code == 200
    again = client.post("/step", json={"id": hit[0], "action": "look around"})
    assert again.status_code == 200 and again.json()["observation"].startswith("This room")


def test_agentgym_items_are_its_servers_list():
    items = agentgym_items()
    kept = [t for t in TASKS if t.task_id not in AGENTGYM_SKIPPED]
    assert len(kept) == 23 and "2-3" in {t.task_id for t in kept}  # AgentGym issue #49
    assert len(items) == sum(SCIENCEWORLD_VARIATIONS[t.task_id] for t in kept) == 4639
    assert [(t.task_id, v) for t, v in (items[0], items[29], items[30])] == [
        ("1-1", 0),
        ("1-1", 29),
        ("1-2", 0),
    ]
    for n in (0, 29, 30, 2500, 4638):
        task, variation = items[n]
        assert agentgym_index(task.task_id, variation) == n
    with pytest.raises(KeyError):
        agentgym_index("5-1", 0)
    with pytest.raises(IndexError, match="0 to 4638"):
        agentgym_item(4639)


def test_the_variation_counts_are_the_simulators(session):
    assert {t.task_id: session.num_variations(t) for t in TASKS} == SCIENCEWORLD_VARIATIONS
