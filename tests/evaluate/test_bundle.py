"""Bundles and offline verification on a real SwiftSage run (tiny Swift, scripted LLM)."""

import io
import json
import tarfile

import pytest

from helpers.llm_server import Reply
from recipes.bundle import bundle
from recipes.evaluate import evaluate
from recipes.verify import replay_bundle
from swiftsage.evaluate.reproduce.bundle import (
    EPISODES,
    MANIFEST,
    RESPONSES,
    BundleError,
    read_bundle,
)

PLAN = "Q1: the task is to find a non-living thing.\nQ2: go to the kitchen."


@pytest.fixture(scope="module")
def swiftsage_run(tiny_stack, compose_cfg, tmp_path_factory):
    """Two SwiftSage episodes of 4-2 (12 steps at most), Sage answering over real HTTP."""
    from helpers.llm_server import ScriptedLLMServer

    def respond(body):
        prompt = body["messages"][-1]["content"]
        if "Action 1:" in prompt:
            return Reply("Action 1: TELEPORT(kitchen)\nAction 2: LOOK(bowl)", prompt_tokens=400)
        return Reply(PLAN, prompt_tokens=900)

    out = tmp_path_factory.mktemp("bundle-run")
    with ScriptedLLMServer(respond) as server:
        cfg = compose_cfg(
            *tiny_stack, "recipe=evaluate", "agent=swiftsage", "eval=smoke", "eval.tasks=[4-2]",
            "eval.step_limit=12", "llm=vllm", "llm.model=openai/scripted",
            f"llm.api_base={server.base_url}", "llm.retry.max_retries=0", f"paths.outputs={out}",
            f"llm.cache_dir={out}/llm_cache", "logger=none", "env.num_workers=1",
        )  # fmt: skip
        run = evaluate(cfg, out / "hydra")
    assert run.summary.errors == 0 and run.summary.finished == 2
    return run, out


def _rewrite(source, target, edit):
    """Copy a bundle, passing each member's bytes through ``edit(name, data)``."""
    with tarfile.open(source, "r:gz") as old, tarfile.open(target, "w:gz") as new:
        for member in old.getmembers():
            data = edit(member.name, old.extractfile(member).read())
            member.size = len(data)
            new.addfile(member, io.BytesIO(data))
    return target


def test_a_bundle_replays_exactly_and_tampering_is_found(swiftsage_run, compose_cfg, tmp_path):
    run, out = swiftsage_run
    manifest = bundle(compose_cfg(), out, run=str(run.folder))
    path = run.folder / "bundle.tar.gz"
    assert manifest.episodes == 2 and manifest.responses >= 2 and manifest.missing_responses == 0
    assert manifest.swift["sha256"] and manifest.versions["scienceworld"]
    assert manifest.demo_tasks == ["4-2"]
    clean = replay_bundle(path, tmp_path / "clean")
    assert [c.matched for c in clean.checks] == [True, True], clean.markdown()
    assert not clean.simulator_differs

    records = read_bundle(path).records
    first, second = records
    sage_step = next(i for i, s in enumerate(second.steps, 1) if s.llm_calls)
    dropped = second.steps[sage_step - 1].llm_calls[0]["cache_key"]
    assert all(dropped not in json.dumps(s.llm_calls) for s in first.steps)

    def tamper(name, data):
        if name == EPISODES:  # the first episode's third observation
            lines = [json.loads(line) for line in data.decode().splitlines()]
            lines[0]["steps"][2]["observation"] = "something else"
            return "".join(json.dumps(line) + "\n" for line in lines).encode()
        if name == RESPONSES:  # the second episode's first Sage response
            kept = [line for line in data.decode().splitlines() if dropped not in line]
            return "".join(line + "\n" for line in kept).encode()
        return data

    tampered = replay_bundle(_rewrite(path, tmp_path / "t.tar.gz", tamper), tmp_path / "t")
    bad_obs, missing = tampered.checks
    assert not bad_obs.matched and bad_obs.mismatch.startswith("step 3: observation differs")
    assert not missing.matched
    assert missing.mismatch.startswith(f"step {sage_step}, LLM call 1: the replay failed")
    assert "CacheMiss" in missing.mismatch and dropped in missing.mismatch


def test_broken_bundles_fail_naming_why(swiftsage_run, compose_cfg, tmp_path):
    run, out = swiftsage_run
    path = tmp_path / "b.tar.gz"
    bundle(compose_cfg(), out, run=str(run.folder), out=str(path))
    cut = tmp_path / "cut.tar.gz"
    cut.write_bytes(path.read_bytes()[: path.stat().st_size // 2])
    with pytest.raises(BundleError, match="truncated or damaged"):
        read_bundle(cut)

    def newer(name, data):
        return json.dumps({**json.loads(data), "format": 99}).encode() if name == MANIFEST else data

    with pytest.raises(BundleError, match="format 99, newer than"):
        read_bundle(_rewrite(path, tmp_path / "new.tar.gz", newer))

    def one_episode(name, data):
        return data.decode().splitlines(keepends=True)[0].encode() if name == EPISODES else data

    with pytest.raises(BundleError, match="truncated: 1 of its 2 episodes"):
        read_bundle(_rewrite(path, tmp_path / "short.tar.gz", one_episode))


def test_another_simulator_version_is_flagged(swiftsage_run, compose_cfg, tmp_path):
    run, out = swiftsage_run
    path = tmp_path / "b.tar.gz"
    bundle(compose_cfg(), out, run=str(run.folder), out=str(path))

    def older(name, data):
        if name != MANIFEST:
            return data
        manifest = json.loads(data)
        manifest["versions"]["scienceworld"] = "1.0.0"
        return json.dumps(manifest).encode()

    report = replay_bundle(_rewrite(path, tmp_path / "old.tar.gz", older), tmp_path / "v")
    assert report.simulator_differs and "ScienceWorld 1.0.0" in report.markdown()
    assert len(report.checks) == 2  # still replayed and reported episode by episode
