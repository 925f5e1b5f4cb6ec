"""The explorer in a real headless Chromium, on a quickstart-sized run (oracle + SwiftSage
with the tiny Swift and Sage over real HTTP): open it, click into an episode, check the step
table and the module colours against the records, diff against the oracle, filter."""

from __future__ import annotations

import pytest

from helpers.llm_server import Reply, ScriptedLLMServer
from recipes.evaluate import evaluate
from recipes.report import report
from swiftsage.config.run import RunConfig
from swiftsage.evaluate.explorer import TagRules, episode_tags
from swiftsage.evaluate.explorer.data import chosen_by, end_reason
from swiftsage.evaluate.explorer.headless import headless_page
from swiftsage.evaluate.play.records import EpisodeLog, read_goals

PLAN = "A1: a bowl. A4: go to the kitchen. A5: look at the bowl."


def rgb(hex_colour: str) -> str:
    r, g, b = (int(hex_colour[i : i + 2], 16) for i in (1, 3, 5))
    return f"rgb({r}, {g}, {b})"


@pytest.fixture(scope="module")
def quickstart_runs(tiny_stack, compose_cfg, tmp_path_factory):
    """``(outputs, cfg, oracle run, swiftsage run)``: both on 4-2 and 7-1, one variation each."""
    outputs = tmp_path_factory.mktemp("explorer-outputs")
    common = [
        "recipe=evaluate",
        "eval=smoke",
        "eval.variations_per_task=1",
        "eval.step_limit=12",
        f"paths.outputs={outputs}",
    ]
    oracle = evaluate(compose_cfg(*common, "agent=oracle", "progress=false"), outputs / "o")

    def respond(body):
        if "Action 1:" in body["messages"][-1]["content"]:
            return Reply("Action 1: TELEPORT(kitchen)\nAction 2: LOOK(bowl)", prompt_tokens=400)
        return Reply(PLAN, prompt_tokens=900)

    with ScriptedLLMServer() as server:
        server.responder = respond
        cfg = compose_cfg(
            *tiny_stack,
            *common,
            "agent=swiftsage",
            "llm=vllm",
            "llm.model=openai/scripted",
            f"llm.api_base={server.base_url}",
            "llm.retry.max_retries=0",
            f"llm.cache_dir={outputs / 'llm_cache'}",  # answered by this server, not a cache
        )
        swiftsage = evaluate(cfg, outputs / "s")
    return outputs, cfg, oracle, swiftsage


def test_the_explorer_opens_and_shows_the_records(quickstart_runs, tmp_path):
    _, cfg, oracle, run = quickstart_runs
    page_file = run.folder / "explorer.html"
    assert page_file.exists() and (oracle.folder / "explorer.html").exists()
    records = sorted(EpisodeLog(run.folder / "episodes.jsonl"), key=lambda r: r.task_id)
    gold = {r.task_id: r for r in EpisodeLog(oracle.folder / "episodes.jsonl")}
    colours = dict(cfg.explorer.module_colours)
    with headless_page() as page:
        page.goto(page_file.as_uri())
        page.wait_for_selector("body[data-ready=true]")
        assert page.locator("#grid td.cell").count() == len(records) == 2
        assert page.locator("#run-select option").count() == 2  # the run and the oracle's

        record = next(r for r in records if r.task_id == "4-2")
        page.click("#grid td.cell[title^='4-2 ']")
        page.wait_for_selector("body[data-episode]")
        rows = page.locator("#steps tbody tr.step")
        assert rows.count() == len(record.steps)
        goal = read_goals(run.folder)[("4-2", record.variation)]
        assert page.inner_text("#ep-goal") == f"goal: {goal}" and len(goal) > 20
        assert page.inner_text("#ep-ended") == "ended: " + end_reason(record, 12)
        legend = page.inner_text("#legend")
        assert "swift" in legend and "sage" in legend and "✓ valid" in legend
        assert "{" not in page.inner_text("#steps")  # no raw JSON anywhere in the steps
        modules = set()
        for i, step in enumerate(record.steps):
            row = rows.nth(i)
            assert row.locator("td.action").inner_text() == step.action
            assert row.get_attribute("data-module") == step.module
            assert row.locator("td.module").inner_text() == chosen_by(step)
            dropped = row.locator("ul.dropped li")
            assert dropped.count() == len(step.info.get("buffer_dropped", ()))
            for j in range(dropped.count()):
                assert dropped.nth(j).get_attribute("data-reason")
            band = row.locator("td.band").evaluate("e => getComputedStyle(e).backgroundColor")
            assert band == rgb(colours[step.module])
            assert row.locator("td.score").inner_text() == str(step.score)
            marks = row.locator("ul.cands li").evaluate_all("ls => ls.map(l => l.dataset.valid)")
            valid = step.info.get("candidates_valid")
            if step.candidates and valid is not None:
                assert marks == [str(v).lower() for v in valid]
            modules.add(step.module)
        assert modules == {"swift", "sage"}  # both bands are drawn, in different colours
        call = next(i for i, s in enumerate(record.steps) if s.info.get("sage_call"))
        details = rows.nth(call).locator("td.details")
        assert "switch: " + record.steps[call].info["switch_reason"] in details.inner_text()
        assert details.locator("ul.buffer li").count() == len(
            record.steps[call].info["buffer_actions"]
        )

        # the diff view opens on the oracle's run; its first divergence is highlighted
        oracle_actions = [s.executed for s in gold["4-2"].steps]
        ours = [s.executed for s in record.steps]
        length = max(len(ours), len(oracle_actions))
        first = 1 + next(i for i in range(length) if ours[i : i + 1] != oracle_actions[i : i + 1])
        assert page.locator("#diff-table tr.diverge").get_attribute("data-step") == str(first)
        assert f"first divergence at step {first}" in page.inner_text("#diff-note")

        page.locator("#curve circle").nth(2).click()  # a point of the score curve
        assert page.locator("tr.step.hi").get_attribute("data-step") == "3"

        page.click("#back")
        # the tag filter offers exactly the tags the rules give the records, and filters by them
        typed = RunConfig.of(cfg)
        rules = TagRules.from_config(typed.explorer, typed.eval.step_limit)
        tags = {r.task_id: {t.name for t in episode_tags(r, rules)} for r in records}
        offered = page.locator("#f-tag option").evaluate_all("os => os.map(o => o.value)")
        assert set(offered) == {"", *set().union(*tags.values())}
        for name in offered[1:]:
            page.select_option("#f-tag", name)
            shown = page.locator("#episode-list tbody tr td:first-child").all_inner_texts()
            assert sorted(shown) == sorted(task for task, found in tags.items() if name in found)
        page.select_option("#f-tag", "")
        page.select_option("#f-task", "7-1")
        assert page.locator("#episode-list tbody tr").count() == 1
        assert page.locator("#grid td.cell.dim").count() == 1
        shot = tmp_path / "explorer.png"
        page.screenshot(path=str(shot), full_page=True)
    assert shot.stat().st_size > 10_000


def test_the_report_writes_an_index_over_the_runs(quickstart_runs, compose_cfg, tmp_path):
    outputs, *_ = quickstart_runs
    cfg = compose_cfg("recipe=report", f"paths.outputs={outputs}")
    report(cfg, tmp_path, eval_name="smoke")
    with headless_page() as page:
        page.goto((tmp_path / "explorer.html").as_uri())
        page.wait_for_selector("body[data-ready=true]")
        labels = page.locator("#run-select option").all_inner_texts()
        assert sorted(label.split("@")[0] for label in labels) == ["oracle", "swiftsage"]
        opened = page.locator("#run-select").evaluate("s => s.options[s.selectedIndex].text")
        assert opened.startswith("swiftsage")  # the first run that is not the oracle's
        assert "cell colour: score" in page.inner_text("#grid-legend")
        oracle_label = next(label for label in labels if label.startswith("oracle"))
        page.select_option("#run-select", index=labels.index(oracle_label))
        assert page.locator("#grid td.cell").count() == 2
        page.locator("#grid td.cell").first.click()
        page.wait_for_selector("body[data-episode]")
        assert page.locator("#steps tbody tr.step[data-module=oracle]").count() > 0
