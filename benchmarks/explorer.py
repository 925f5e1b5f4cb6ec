"""The explorer's page size and time to first render for a 270-episode run.

    python benchmarks/explorer.py [--runs outputs/runs] [--episodes 270] [--steps 300]

Synthesises a run from recorded episodes (every ``episodes.jsonl`` under ``--runs``, e.g.
after ``make quickstart``): ``--episodes`` episodes spread over the 30 tasks, each one a
recorded episode of a non-oracle agent whose steps are repeated up to ``--steps`` (the step
limit), with the oracle's recorded episodes embedded for the diff view. It writes the
run's ``explorer.html`` and opens it in headless Chromium (``/usr/bin/chromium``), printing
the page size, the time to write it, the time from navigation to the rendered run view
(target: under 2 s), and the time to open one episode of ``--steps`` steps.

Repeated steps compress far better than real ones, so the same page is also measured with
every episode stored uncompressed (gzip level 0): an upper bound on a real run's size, and
the worst case for rendering and opening.
"""

from __future__ import annotations

import argparse
import base64
import gzip
import json
import re
import statistics
import tempfile
import time
from dataclasses import replace
from pathlib import Path

from omegaconf import OmegaConf

from common import compose_run
from swiftsage.evaluate.explorer import write_explorer
from swiftsage.evaluate.explorer.data import episode_detail, pack, unpack
from swiftsage.evaluate.explorer.headless import headless_page
from swiftsage.evaluate.explorer.page import render_page
from swiftsage.evaluate.play.records import EpisodeLog, EpisodeRecord
from swiftsage.tasks import TASK_IDS


def recorded(root: Path) -> tuple[list[EpisodeRecord], list[EpisodeRecord]]:
    """``(agents', oracle's)`` finished episodes with steps under ``root``."""
    agents, oracle = [], []
    for path in sorted(root.glob("*/*/episodes.jsonl")):
        for record in EpisodeLog(path).finished().values():
            if record.steps:
                (oracle if record.agent == "oracle" else agents).append(record)
    return agents, oracle


def stretched(source: EpisodeRecord, task_id: str, variation: int, steps: int) -> EpisodeRecord:
    """``source`` as the episode ``(task_id, variation)``, its steps repeated to ``steps``."""
    cycle = [source.steps[i % len(source.steps)] for i in range(steps)]
    return replace(source, task_id=task_id, variation=variation, steps=tuple(cycle), trials=())


def write_run(folder: Path, agent: str, step_limit: int, records: list[EpisodeRecord]) -> None:
    folder.mkdir(parents=True)
    config = {"agent": {"name": agent}, "eval": {"step_limit": step_limit}}
    (folder / "config.yaml").write_text(OmegaConf.to_yaml(config))
    log = EpisodeLog(folder / "episodes.jsonl")
    for record in records:
        log.append(record)


def synthesise(root: Path, out: Path, episodes: int, steps: int) -> Path:
    agents, oracle = recorded(root)
    if not agents:
        raise SystemExit(f"no recorded episodes under {root}: run `make quickstart` first")
    slots = [(TASK_IDS[i % len(TASK_IDS)], i // len(TASK_IDS)) for i in range(episodes)]
    run = [stretched(agents[i % len(agents)], t, v, steps) for i, (t, v) in enumerate(slots)]
    write_run(out / "agent" / "synthetic0001", agents[0].agent, steps, run)
    if oracle:
        gold = [replace(oracle[i % len(oracle)], task_id=t, variation=v)
                for i, (t, v) in enumerate(slots)]  # fmt: skip
        write_run(out / "oracle" / "synthetic0002", "oracle", steps, gold)
    return out / "agent" / "synthetic0001"


def source_ratio(root: Path) -> float:
    """How much gzip shrinks the recorded episodes' page data, none of it repeated."""
    agents, oracle = recorded(root)
    details = [json.dumps(episode_detail(r), separators=(",", ":")) for r in agents + oracle]
    return sum(len(d) for d in details) / sum(len(base64.b64decode(pack(json.loads(d))))
                                               for d in details)  # fmt: skip


def uncompressed_copy(page: Path) -> Path:
    """``page`` with every episode's detail re-packed at gzip level 0 (stored, not shrunk)."""
    text = page.read_text()
    embedded = re.search(r'type="application/json">(.*?)</script>', text, re.S).group(1)
    data = json.loads(embedded)
    for run in data["runs"]:
        for episode in run["episodes"]:
            raw = json.dumps(unpack(episode["detail"]), separators=(",", ":")).encode()
            stored = gzip.compress(raw, compresslevel=0, mtime=0)
            episode["detail"] = base64.b64encode(stored).decode("ascii")
    copy = page.with_name("explorer-uncompressed.html")
    copy.write_text(render_page(data), encoding="utf-8")
    return copy


def measure(page: Path, loads: int, steps: int) -> None:
    """Print the size, first render and episode opening time of ``page``."""
    renders, wall, opens = [], [], []
    for _ in range(loads):
        with headless_page() as browser:
            start = time.perf_counter()
            browser.goto(page.as_uri())
            browser.wait_for_selector("body[data-ready=true]")
            wall.append(time.perf_counter() - start)
            renders.append(float(browser.get_attribute("body", "data-ready-ms")) / 1000)
            start = time.perf_counter()
            browser.locator("#grid td.cell").first.click()
            browser.wait_for_selector("body[data-episode]")
            opens.append(time.perf_counter() - start)
    print(f"  {page.name}: {page.stat().st_size / 1e6:.2f} MB")
    print(
        f"  first render (navigation → run view drawn): median {statistics.median(renders):.2f} s"
        f" over {loads} loads (target < 2 s); load call {statistics.median(wall):.2f} s"
    )
    print(f"  open one {steps}-step episode (decompress, steps, diff): "
          f"median {statistics.median(opens):.2f} s")  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runs", type=Path, default=Path("outputs/runs"))
    parser.add_argument("--episodes", type=int, default=270)
    parser.add_argument("--steps", type=int, default=300)
    parser.add_argument("--loads", type=int, default=3)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = synthesise(args.runs, Path(tmp), args.episodes, args.steps)
        compare = sorted(Path(tmp).glob("oracle/*"))
        start = time.perf_counter()
        page = write_explorer(folder, compose_run().explorer, compare)
        written = time.perf_counter() - start
        raw = (folder / "episodes.jsonl").stat().st_size
        print(
            f"{args.episodes} episodes × {args.steps} steps (oracle embedded: {bool(compare)});"
            f" records {raw / 1e6:.1f} MB; explorer.html written in {written:.2f} s"
        )
        measure(page, args.loads, args.steps)
        copy = uncompressed_copy(page)
        measure(copy, args.loads, args.steps)
        ratio = source_ratio(args.runs)
        print(
            f"gzip shrinks the recorded (unrepeated) episodes {ratio:.1f}x: a real run of this "
            f"size would be about {copy.stat().st_size / ratio / 1e6:.1f} MB"
        )


if __name__ == "__main__":
    main()
