"""A scripted OpenAI-compatible chat-completions server on 127.0.0.1, for offline tests.

Tests queue :class:`Reply` objects with :meth:`ScriptedLLMServer.script` (status codes such
as 429 or 500, stalls, any text and token usage); when the queue is empty the server asks
its ``responder`` (a function of the request body). Every request body is recorded, so a
test can count requests and inspect what the real client sent.

Concurrency is observed here, not timed: :attr:`in_flight` and :attr:`max_in_flight` count
requests being answered; :meth:`expect_overlap` holds every request until that many are in
flight at once (it only returns if the client really overlaps them); :meth:`hold` keeps the
requests after the first ``passed`` waiting until :meth:`release`.
"""

from __future__ import annotations

import json
import threading
import time
from collections import deque
from collections.abc import Callable
from contextlib import suppress
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any


@dataclass(frozen=True)
class Reply:
    """One scripted answer: a completion (status 200) or an error status."""

    text: str = "ok"
    status: int = 200
    prompt_tokens: int = 10
    completion_tokens: int = 5
    delay_s: float = 0.0  # stall this long before answering (the client may time out)
    headers: dict[str, str] = field(default_factory=dict)
    choices: tuple[str, ...] = ()  # several answers (a call with ``n`` > 1); else ``text``


Responder = Callable[[dict[str, Any]], Reply]


def _default_responder(_: dict[str, Any]) -> Reply:
    return Reply()


class ScriptedLLMServer:
    """``POST /v1/chat/completions`` answered from a script; a context manager."""

    def __init__(self, responder: Responder = _default_responder) -> None:
        self.responder = responder
        self.requests: list[dict[str, Any]] = []
        self.request_headers: list[dict[str, str]] = []
        self._queue: deque[Reply] = deque()
        self._lock = threading.Lock()
        self._changed = threading.Condition(self._lock)
        self._closing = threading.Event()
        self.arrived = 0  # requests received, answered or not
        self.in_flight = 0
        self.max_in_flight = 0
        self._overlap: int | None = None  # hold requests until this many are in flight
        self.overlapped = threading.Event()
        self._pass: int | None = None  # requests let through before the rest are held
        self._httpd = ThreadingHTTPServer(("127.0.0.1", 0), self._handler_class())
        self._httpd.daemon_threads = True
        self._thread = threading.Thread(
            target=self._httpd.serve_forever, kwargs={"poll_interval": 0.05}, daemon=True
        )
        self._thread.start()

    @property
    def base_url(self) -> str:
        """The ``api_base`` to give an OpenAI-compatible client."""
        return f"http://127.0.0.1:{self._httpd.server_address[1]}/v1"

    def script(self, *replies: Reply) -> None:
        """Queue replies, answered in order before the responder is asked."""
        with self._lock:
            self._queue.extend(replies)

    @property
    def count(self) -> int:
        with self._lock:
            return len(self.requests)

    def expect_overlap(self, requests: int) -> None:
        """Hold each request until ``requests`` are in flight at once (then never again)."""
        with self._lock:
            self._overlap = requests
            self.overlapped.clear()

    def hold(self, passed: int = 0) -> None:
        """Let ``passed`` more requests through, then hold the rest until :meth:`release`."""
        with self._lock:
            self._pass = self.arrived + passed

    def release(self) -> None:
        with self._changed:
            self._pass = None
            self._changed.notify_all()

    def wait_in_flight(self, requests: int, timeout_s: float = 120.0) -> bool:
        """Wait until ``requests`` are in flight (``False`` if that never happened)."""
        with self._changed:
            return self._changed.wait_for(lambda: self.in_flight >= requests, timeout_s)

    def _enter(self) -> int:
        with self._changed:
            number, self.arrived = self.arrived, self.arrived + 1
            self.in_flight += 1
            self.max_in_flight = max(self.max_in_flight, self.in_flight)
            self._changed.notify_all()
            return number

    def _wait_turn(self, number: int) -> None:
        """Block while an overlap is expected or the gate holds this request (hang guard:
        the server's closing)."""
        with self._changed:
            if self._overlap is not None and self.in_flight >= self._overlap:
                self._overlap = None
                self.overlapped.set()
                self._changed.notify_all()
            while not self._closing.is_set() and (
                self._overlap is not None or (self._pass is not None and number >= self._pass)
            ):
                self._changed.wait(0.5)

    def _leave(self) -> None:
        with self._changed:
            self.in_flight -= 1
            self._changed.notify_all()

    def close(self) -> None:
        self._closing.set()
        self._httpd.shutdown()
        self._httpd.server_close()
        self._thread.join(timeout=5)

    def __enter__(self) -> ScriptedLLMServer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _next_reply(self, body: dict[str, Any], headers: dict[str, str]) -> Reply:
        with self._lock:
            self.requests.append(body)
            self.request_headers.append(headers)
            if self._queue:
                return self._queue.popleft()
        return self.responder(body)

    def _handler_class(self) -> type[BaseHTTPRequestHandler]:
        server = self

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, *args: object) -> None:  # keep test output clean
                pass

            def do_POST(self) -> None:
                if not self.path.endswith("/chat/completions"):
                    self._send(404, {"error": {"message": f"no route {self.path}"}})
                    return
                length = int(self.headers.get("Content-Length", 0))
                body = json.loads(self.rfile.read(length) or b"{}")
                number = server._enter()
                try:
                    server._wait_turn(number)
                    reply = server._next_reply(body, dict(self.headers.items()))
                    if reply.delay_s:
                        server._closing.wait(reply.delay_s)
                    if reply.status != 200:
                        error = {"message": f"scripted status {reply.status}", "type": "scripted"}
                        self._send(reply.status, {"error": error}, reply.headers)
                        return
                    self._send(200, _completion(body, reply), reply.headers)
                finally:
                    server._leave()

            def _send(self, status: int, payload: dict, headers: dict | None = None) -> None:
                data = json.dumps(payload).encode()
                with suppress(BrokenPipeError, ConnectionResetError):
                    self.send_response(status)
                    self.send_header("Content-Type", "application/json")
                    self.send_header("Content-Length", str(len(data)))
                    for key, value in (headers or {}).items():
                        self.send_header(key, value)
                    self.end_headers()
                    self.wfile.write(data)

        return Handler


def _completion(body: dict[str, Any], reply: Reply) -> dict[str, Any]:
    """An OpenAI chat-completion object carrying ``reply``."""
    return {
        "id": f"chatcmpl-scripted-{time.monotonic_ns()}",
        "object": "chat.completion",
        "created": int(time.time()),
        "model": body.get("model", "scripted"),
        "choices": [
            {"index": i, "message": {"role": "assistant", "content": text}, "finish_reason": "stop"}
            for i, text in enumerate(reply.choices or (reply.text,))
        ],
        "usage": {
            "prompt_tokens": reply.prompt_tokens,
            "completion_tokens": reply.completion_tokens,
            "total_tokens": reply.prompt_tokens + reply.completion_tokens,
        },
    }
