"""Replayable result bundles: one archive holding everything needed to re-check a run.

A bundle (``bundle.tar.gz``) holds the run's resolved config (secrets were removed when it
was saved), its finished episode records (Swift's ranked candidates are in the steps), the
cached LLM response of every call the records name, the train-split oracle trajectories
its prompts drew demonstrations from, the Swift checkpoint's id and content hash, and the
versions it was made with. :mod:`swiftsage.evaluate.reproduce.verify` replays it offline.
"""

from __future__ import annotations

import hashlib
import io
import json
import tarfile
import zlib
from collections.abc import Iterable, Iterator
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf

from swiftsage.agents.config import AgentConfig, Part
from swiftsage.errors import ConfigError
from swiftsage.evaluate.play.records import EpisodeRecord, finished_by_key, run_records
from swiftsage.evaluate.reproduce.provenance import current_versions, read_provenance
from swiftsage.llm.cache import ResponseCache
from swiftsage.llm.config import LLMConfig
from swiftsage.mappings import as_mapping, load_mapping
from swiftsage.swift.config import ModelConfig

BUNDLE_FORMAT = 1
MANIFEST = "manifest.json"
CONFIG = "config.yaml"
EPISODES = "episodes.jsonl"
RESPONSES = "responses.jsonl"
DEMOS = "trajectories"  # <DEMOS>/train/<task>.jsonl


class BundleError(ConfigError):
    """A bundle that cannot be written or read as it is."""


def recorded_calls(record: EpisodeRecord) -> Iterator[tuple[int, int, dict[str, Any]]]:
    """``(step, call, record)`` of every LLM call of an episode, steps counted from 1;
    a trial's closing calls (a reflection) count with its last step."""
    ends: dict[int, list[dict[str, Any]]] = {}
    position = 0
    for trial in record.trials:
        position += trial.steps
        ends.setdefault(position, []).extend(trial.llm_calls)
    for step_no, step in enumerate(record.steps, 1):
        calls = [*step.llm_calls, *ends.get(step_no, ())]
        for call_no, call in enumerate(calls, 1):
            yield step_no, call_no, call


def swift_checkpoint(model: ModelConfig, folder: Path) -> dict[str, Any]:
    """The Swift checkpoint's id and SHA-256 over its files (``folder``: where the one
    trained here is), or the released model's name."""
    if not model.trainable:
        return {"id": str(model.backbone.get("name_or_path", model.name)), "sha256": None}
    if not folder.is_dir():
        return {"id": folder.name, "sha256": None}
    digest = hashlib.sha256()
    for path in sorted(p for p in folder.rglob("*") if p.is_file()):
        digest.update(str(path.relative_to(folder)).encode())
        with path.open("rb") as handle:
            for chunk in iter(lambda: handle.read(1 << 20), b""):
                digest.update(chunk)
    return {"id": folder.name, "sha256": digest.hexdigest()}


@dataclass(frozen=True)
class Manifest:
    format: int
    agent: str
    episodes: int
    responses: int
    missing_responses: int  # calls the records name but the cache did not hold
    uncached_calls: int  # calls made without the cache (sampled ones): not replayable
    versions: dict[str, str]
    swift: dict[str, Any] | None
    demo_tasks: list[str]


def _demo_shards(agent: AgentConfig, store: Path, tasks: Iterable[str]) -> dict[str, Path]:
    """The train-split trajectory shards the run's prompts may draw demonstrations from."""
    if not ({Part.sage, Part.demos} & set(agent.parts)):
        return {}
    from swiftsage.data.demos import DEMO_SPLIT

    shards = {t: store / DEMO_SPLIT / f"{t}.jsonl" for t in tasks}
    return {t: path for t, path in shards.items() if path.is_file()}


def _add(tar: tarfile.TarFile, name: str, data: bytes) -> None:
    info = tarfile.TarInfo(name)
    info.size = len(data)
    info.mtime = 0  # the same run gives the same archive
    tar.addfile(info, io.BytesIO(data))


def saved_config(folder: Path) -> DictConfig:
    """The config an evaluation run saved in its folder (resolved, secrets removed)."""
    if not (Path(folder) / CONFIG).is_file():
        raise BundleError(f"{folder} is not an evaluation run folder (no {CONFIG})")
    return load_mapping(Path(folder) / CONFIG)


@dataclass(frozen=True)
class BundledRun:
    """What a run's saved config says a bundle of it must hold: who played (``agent``),
    its LLM (``llm``: the cache its responses are in), its Swift (``model``, trained into
    ``swift``) and the oracle store its demonstrations came from (``trajectories``)."""

    agent: AgentConfig
    llm: LLMConfig
    model: ModelConfig
    swift: Path
    trajectories: Path


def write_bundle(folder: Path, out: Path, run: BundledRun) -> Manifest:
    """Bundle the run in ``folder`` (its saved config read as ``run``) into ``out``."""
    folder = Path(folder)
    records = list(finished_by_key(run_records(folder)).values())
    if not records:
        raise BundleError(f"{folder} has no finished episodes to bundle")
    uses_cache = run.agent.uses_llm and run.llm.cache
    cache = ResponseCache(Path(run.llm.cache_dir)) if uses_cache else None
    responses: dict[str, dict[str, Any]] = {}
    missing = uncached = 0
    for record in records:
        for _, _, call in recorded_calls(record):
            key = call.get("cache_key")
            if key is None:
                uncached += 1
                continue
            hit = cache.get(key) if cache is not None and key not in responses else None
            if hit is not None:
                responses[key] = {"key": key, "model": call["model"], **asdict(hit)}
            elif key not in responses:
                missing += 1
    shards = _demo_shards(run.agent, run.trajectories, sorted({r.task_id for r in records}))
    manifest = Manifest(
        format=BUNDLE_FORMAT,
        agent=run.agent.name,
        episodes=len(records),
        responses=len(responses),
        missing_responses=missing,
        uncached_calls=uncached,
        versions=read_provenance(folder) or current_versions(),
        swift=swift_checkpoint(run.model, run.swift) if run.agent.uses_swift else None,
        demo_tasks=sorted(shards),
    )
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    episodes = "".join(json.dumps(r.to_dict(), ensure_ascii=False) + "\n" for r in records)
    lines = "".join(json.dumps(r, ensure_ascii=False) + "\n" for r in responses.values())
    with tarfile.open(out, "w:gz") as tar:
        _add(tar, MANIFEST, json.dumps(asdict(manifest), indent=1).encode())
        _add(tar, CONFIG, (folder / CONFIG).read_bytes())
        _add(tar, EPISODES, episodes.encode())
        _add(tar, RESPONSES, lines.encode())
        for task, path in shards.items():
            _add(tar, f"{DEMOS}/train/{task}.jsonl", path.read_bytes())
    return manifest


@dataclass(frozen=True)
class Bundle:
    """A bundle read back: its manifest, config, records, responses and demonstration shards."""

    manifest: Manifest
    config: DictConfig
    records: list[EpisodeRecord]
    responses: list[dict[str, Any]]
    demo_shards: dict[str, bytes]


def _read(tar: tarfile.TarFile, member: tarfile.TarInfo) -> bytes:
    """A regular file's bytes."""
    handle = tar.extractfile(member)
    if handle is None:  # only for members that are not regular files or links
        raise tarfile.TarError(f"{member.name} cannot be read as a file")
    return handle.read()


def read_bundle(path: Path) -> Bundle:
    """Read and check a bundle; a truncated, damaged or too new one fails here, naming why."""
    path = Path(path)
    if not path.is_file():
        raise BundleError(f"no bundle at {path}")
    try:
        with tarfile.open(path, "r:gz") as tar:
            files = {m.name: _read(tar, m) for m in tar.getmembers() if m.isfile()}
    except (tarfile.TarError, EOFError, OSError, zlib.error) as err:
        raise BundleError(f"bundle {path} is truncated or damaged: {err}") from err
    absent = [name for name in (MANIFEST, CONFIG, EPISODES, RESPONSES) if name not in files]
    if absent:
        raise BundleError(f"bundle {path} is incomplete: it lacks {absent}")
    raw = json.loads(files[MANIFEST])
    if raw.get("format", 0) > BUNDLE_FORMAT:
        raise BundleError(
            f"bundle {path} has format {raw.get('format')}, newer than this swiftsage reads "
            f"(≤ {BUNDLE_FORMAT}): update swiftsage to verify it"
        )
    manifest = Manifest(**raw)
    lines = files[EPISODES].decode().splitlines()
    records = [EpisodeRecord.from_dict(json.loads(line)) for line in lines if line]
    if len(records) != manifest.episodes:
        raise BundleError(
            f"bundle {path} is truncated: {len(records)} of its {manifest.episodes} episodes "
            f"are there (the last one read: "
            f"{records[-1].task_id}/{records[-1].variation})"
            if records
            else f"bundle {path} is truncated: none of its {manifest.episodes} episodes is there"
        )
    responses = [json.loads(line) for line in files[RESPONSES].decode().splitlines() if line]
    prefix = f"{DEMOS}/train/"
    shards = {
        name.removeprefix(prefix).removesuffix(".jsonl"): data
        for name, data in files.items()
        if name.startswith(prefix)
    }
    config = as_mapping(OmegaConf.create(files[CONFIG].decode()), f"{CONFIG} of bundle {path}")
    return Bundle(manifest, config, records, responses, shards)
