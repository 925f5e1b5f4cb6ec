"""Damaged state: each case ends in one line naming the file and the fix, or in a repair
that keeps every good record."""

from __future__ import annotations

import json
import logging
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from transformers import T5Config, T5ForConditionalGeneration

from helpers.paths import GOLDEN, ROOT
from swiftsage.errors import UnwritableError
from swiftsage.evaluate.play.records import EpisodeLog
from swiftsage.jsonl import quarantine_path, read_lines
from swiftsage.llm.cache import ResponseCache
from swiftsage.swift.artifact import CorruptArtifactError, SwiftMeta, export_artifact
from swiftsage.swift.policy import SwiftPolicy
from swiftsage.swift.tokenizer import train_t5_tokenizer

RECORDS = GOLDEN / "records"
KEY = ("task_id", "variation", "agent", "config_hash")


def test_a_malformed_line_inside_the_records_is_quarantined(tmp_path, caplog):
    lines = [
        line
        for name in ("oracle", "random", "swift_only")
        for line in (RECORDS / f"{name}.jsonl").read_text().splitlines(keepends=True)
    ]
    assert len(lines) >= 3
    bad = '{"task_id": "4-2", "variation": 2\n'  # cut off inside the object
    path = tmp_path / "episodes.jsonl"
    path.write_text("".join([lines[0], bad, *lines[1:]]))
    with caplog.at_level(logging.WARNING):
        log = EpisodeLog(path)
    assert path.read_text() == "".join(lines)  # every good line kept, in order
    assert [r.key for r in log] == [tuple(json.loads(line)[k] for k in KEY) for line in lines]
    assert quarantine_path(path).read_text() == bad
    message = " ".join(r.getMessage() for r in caplog.records)
    assert str(path) in message and str(quarantine_path(path)) in message
    assert "1 malformed line" in message
    EpisodeLog(path)  # a second open finds nothing more to move
    assert quarantine_path(path).read_text() == bad


def test_a_reader_skips_a_malformed_line_with_a_warning(tmp_path, caplog):
    path = tmp_path / "episodes.jsonl"
    path.write_text('{"a": 1}\nnot json\n{"a": 2}\n')
    with caplog.at_level(logging.WARNING):
        assert list(read_lines(path)) == [{"a": 1}, {"a": 2}]
    assert f"{path} line 2" in caplog.text
    assert path.read_text().count("\n") == 3  # readers never rewrite the file


@pytest.fixture(scope="module")
def tiny_artifact(tmp_path_factory) -> Path:
    """A Swift artifact as training exports it: a small random T5 and its tokenizer."""
    root = tmp_path_factory.mktemp("artifact")
    texts = [f"go to room {i}; open door {i}; look at thing {i}" for i in range(200)]
    tokenizer = train_t5_tokenizer(texts, root / "tokenizer", vocab_size=120)
    config = T5Config(vocab_size=len(tokenizer), d_model=16, d_ff=32, d_kv=8, num_heads=2,
                      num_layers=1, num_decoder_layers=1, decoder_start_token_id=0)  # fmt: skip
    meta = SwiftMeta(data_format="v4", k=10, drop_actions=[], drop_action_prefixes=[],
                     max_source_length=64)  # fmt: skip
    model = T5ForConditionalGeneration(config)
    return export_artifact(model, tokenizer, meta, root / "swift" / "abc123", "{}\n")


def test_a_truncated_artifact_is_named_with_the_force_fix(tiny_artifact):
    SwiftPolicy.from_artifact(tiny_artifact)  # whole, it loads
    weights = tiny_artifact / "model.safetensors"
    data = weights.read_bytes()
    weights.write_bytes(data[: len(data) // 2])
    with pytest.raises(CorruptArtifactError) as err:
        SwiftPolicy.from_artifact(tiny_artifact)
    message = str(err.value)
    assert str(tiny_artifact) in message and "force=true" in message
    assert "\n" not in message


def test_an_unwritable_response_cache_names_its_path_and_the_option(tmp_path):
    blocked = tmp_path / "a-file"
    blocked.write_text("not a folder\n")  # (permissions do not stop root: a file blocks it)
    with pytest.raises(UnwritableError) as err:
        ResponseCache(blocked / "llm_cache")
    message = str(err.value)
    assert str(blocked / "llm_cache" / "responses.sqlite") in message
    assert "llm.cache_dir=" in message and "\n" not in message


def _default_ctrl_c() -> None:
    """In the child, before exec: SIGINT at its default, whatever this process has."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


@pytest.mark.integration
def test_ctrl_c_keeps_the_episodes_and_says_how_to_resume(tmp_path):
    """A real run in its own process group, interrupted as a terminal's Ctrl-C does.

    The oracle's gold paths of 10-1 are ~130 steps long: when the first of ten episodes is
    recorded, several episodes' worth of play is left (a random agent's episodes can end
    within a few steps, all of them before the interrupt arrives). The run starts with
    Python's Ctrl-C handler, as from a terminal: a test process started in the background
    by a non-interactive shell ignores SIGINT, and its children inherit that (Python then
    installs no handler, and the run would play on)."""
    outputs = tmp_path / "outputs"
    command = [
        sys.executable, "run.py", "recipe=evaluate", "agent=oracle", "eval=smoke",
        "eval.tasks=[10-1]", "eval.variations_per_task=10", "eval.step_limit=200",
        "logger=none", "progress=false", f"paths.outputs={outputs}",
        f"paths.artifacts={tmp_path / 'artifacts'}", "explorer.enabled=false",
    ]  # fmt: skip
    env = {**os.environ, "PYTHONPATH": f"{ROOT / 'src'}{os.pathsep}{ROOT}"}
    stderr = tmp_path / "stderr"
    with stderr.open("w") as err:
        proc = subprocess.Popen(command, cwd=ROOT, env=env, stdout=subprocess.DEVNULL,
                                stderr=err, start_new_session=True,
                                preexec_fn=_default_ctrl_c)  # fmt: skip
    try:
        deadline = time.monotonic() + 300
        while not any(read_lines(p) for p in outputs.glob("runs/oracle/*/episodes.jsonl")):
            assert proc.poll() is None, stderr.read_text()[-3000:]
            assert time.monotonic() < deadline, "no episode recorded in 300 s"
            time.sleep(0.2)
        os.killpg(proc.pid, signal.SIGINT)
        assert proc.wait(120) == 130, stderr.read_text()[-3000:]
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    (records,) = outputs.glob("runs/oracle/*/episodes.jsonl")
    kept = sum(1 for r in read_lines(records) if r["status"] == "finished")
    last = stderr.read_text().strip().splitlines()[-1]
    assert last == f"interrupted: {kept} episodes kept; rerun the same command to resume"
    assert 1 <= kept < 10
