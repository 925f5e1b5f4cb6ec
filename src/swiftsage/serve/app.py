"""The HTTP API of AgentGym's ``agentenv-sciworld`` server, over our worlds.

Endpoints, request bodies and answers are those of ``agentenv_sciworld/server.py`` and
``environment.py`` in ``WooooDyy/AgentGym``: ``POST /create`` → ``{"id"}``; ``POST /reset``
``{"id", "data_idx"}`` → ``task_name, var_num, task_description, observation, reward,
score, deleted, done``; ``POST /step`` ``{"id", "action"}`` → ``observation, reward,
score, done``; ``POST /close`` → ``true``; ``GET /observation|/detail|/action_hint|
/goals|/task_description|/object_tree|/state?id=``; ``POST /step_visual``. Where AgentGym
answers a refused request with ``200 {"error": …}`` (and an unknown id on ``/close`` with a
500), this server answers a 4xx status with the same ``{"error": …}`` body: one line, no
traceback. An optional bearer token guards every endpoint.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
import secrets
from collections.abc import AsyncIterator
from typing import Any

from fastapi import Depends, FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from pydantic import BaseModel, Field

from swiftsage.serve.worlds import WorldError, WorldHost

log = logging.getLogger(__name__)

MAX_ACTION_CHARS = 1000  # far above any ScienceWorld command; longer bodies are refused


class StepRequestBody(BaseModel):
    id: int
    action: str = Field(max_length=MAX_ACTION_CHARS)


class ResetRequestBody(BaseModel):
    id: int
    data_idx: int


class CloseRequestBody(BaseModel):
    id: int


def _error(status: int, message: str) -> JSONResponse:
    return JSONResponse({"error": message}, status_code=status)


def _invalid(err: RequestValidationError) -> str:
    """A validation error as one line: ``body.data_idx: Input should be a valid integer``."""
    parts = []
    for problem in err.errors():
        if problem.get("type") == "json_invalid":
            parts.append(f"the body is not valid JSON ({problem.get('ctx', {}).get('error', '')})")
            continue
        where = ".".join(str(p) for p in problem.get("loc", ()))
        parts.append(f"{where}: {problem.get('msg', 'invalid')}")
    return "; ".join(parts) or "invalid request"


def make_app(host: WorldHost, *, token: str | None = None, sweep_every_s: float = 5.0) -> FastAPI:
    """The AgentGym-compatible app serving ``host``'s worlds (``token``: required bearer)."""

    @contextlib.asynccontextmanager
    async def lifespan(_: FastAPI) -> AsyncIterator[None]:
        sweeper = asyncio.create_task(_sweep(host, sweep_every_s))
        try:
            yield
        finally:
            sweeper.cancel()

    def authorised(request: Request) -> None:
        if token is None:
            return
        scheme, _, given = request.headers.get("authorization", "").partition(" ")
        if scheme.lower() != "bearer" or not secrets.compare_digest(given.encode(), token.encode()):
            raise WorldError(401, "missing or wrong bearer token (send Authorization: Bearer …)")

    # every endpoint is async: the worlds' state lives on the event loop, unlocked
    app = FastAPI(title="swiftsage ScienceWorld (AgentGym API)", lifespan=lifespan,
                  dependencies=[Depends(authorised)])  # fmt: skip

    @app.exception_handler(WorldError)
    async def refused(_: Request, err: WorldError) -> JSONResponse:
        return _error(err.status, str(err))

    @app.exception_handler(RequestValidationError)
    async def malformed(_: Request, err: RequestValidationError) -> JSONResponse:
        return _error(422, _invalid(err))

    @app.exception_handler(Exception)
    async def failed(_: Request, err: Exception) -> JSONResponse:
        log.error("request failed: %s: %s", type(err).__name__, err)
        return _error(500, f"internal error: {type(err).__name__}: {err}")

    @app.get("/")
    async def hello() -> str:
        return "This is environment ScienceWorld."

    @app.post("/create")
    async def create() -> dict[str, int]:
        return {"id": host.create().id}

    @app.post("/reset")
    async def reset(body: ResetRequestBody) -> dict[str, Any]:
        return await host.reset(body.id, body.data_idx)

    @app.post("/step")
    async def step(body: StepRequestBody) -> dict[str, Any]:
        return await host.step(body.id, body.action)

    @app.post("/step_visual")
    async def step_visual(body: StepRequestBody) -> dict[str, Any]:
        action = body.action.removesuffix("</s>")
        if "Action:" in action:
            action = action.split("Action:")[1].strip()
        return await host.step(body.id, action, visual=True)

    @app.post("/close")
    async def close(body: CloseRequestBody) -> bool:
        host.close_world(body.id)
        return True

    @app.get("/observation")
    async def observation(id: int) -> str:
        return str(host.get(id).info["observation"])

    @app.get("/detail")
    async def detail(id: int) -> dict[str, Any]:
        return dict(host.get(id).info)

    for query in ("action_hint", "goals", "task_description", "object_tree", "state"):
        _add_query(app, host, query)
    return app


def _add_query(app: FastAPI, host: WorldHost, query: str) -> None:
    """``GET /<query>?id=``: a read-only question to the world's simulator."""

    async def answer(id: int) -> Any:
        reply = await host.ask(id, query)
        if query == "state":  # AgentGym's adds the id's info dict
            reply["environment_info"] = dict(host.get(id).info)
        return reply

    app.get(f"/{query}", name=query)(answer)


async def _sweep(host: WorldHost, every_s: float) -> None:
    """Close idle worlds every ``every_s`` seconds."""
    while True:
        await asyncio.sleep(every_s)
        closed = host.close_idle()
        if closed:
            log.info("closed %d idle world(s): %s", len(closed), closed)
