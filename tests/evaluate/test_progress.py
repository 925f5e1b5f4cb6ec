"""Progress that says something from the first minute: steps as well as episodes (an ETA
before the first episode ends), single lines in logs, one training bar over the optimizer
steps."""

from __future__ import annotations

import io

from swiftsage.evaluate.play.progress import EvalProgress


def test_the_bar_counts_steps_so_it_moves_before_an_episode_ends():
    stream = io.StringIO()  # not a terminal: single lines
    bar = EvalProgress(total_steps=60, done_steps=0, episodes=2, done=0, agent="oracle",
                       enabled=True, line_every_s=0.0, stream=stream)  # fmt: skip
    for _ in range(5):
        bar.step()
    bar.show([], 0, force=True)
    first = stream.getvalue().splitlines()[-1]
    assert first.startswith("evaluate oracle: 5/60 steps, ETA ≤") and "ETA ≤?" not in first
    assert "episodes 0/2" in first
    bar.episode_done(unplayed_steps=25)  # ended at step 5 of its 30: the rest counts as done
    bar.show([100], 0, force=True)
    assert "30/60 steps" in stream.getvalue().splitlines()[-1]
    assert "episodes 1/2, score 100.0" in stream.getvalue().splitlines()[-1]
    bar.close()
    assert "\r" not in stream.getvalue()  # logs get whole lines, never a redrawn bar


def test_lines_come_at_most_every_interval():
    stream = io.StringIO()
    bar = EvalProgress(total_steps=10, done_steps=0, episodes=1, done=0, agent="random",
                       enabled=True, refresh_s=0.0, line_every_s=3600.0, stream=stream)  # fmt: skip
    for _ in range(3):
        bar.step()
        bar.show([], 0)
    assert stream.getvalue() == ""  # within the interval: no line yet
    bar.show([], 0, force=True)  # the run's last figures always come out
    assert len(stream.getvalue().splitlines()) == 1
    bar.close()


def test_a_disabled_bar_prints_nothing():
    stream = io.StringIO()
    bar = EvalProgress(total_steps=10, done_steps=0, episodes=1, done=0, agent="x",
                       enabled=False, line_every_s=0.0, stream=stream)  # fmt: skip
    bar.step()
    bar.show([], 0, force=True)
    bar.close()
    assert stream.getvalue() == ""


def test_training_shows_one_bar_over_the_optimizer_steps(compose_cfg, prepared_tiny, tmp_path,
                                                         capfd):  # fmt: skip
    from recipes.train import train_run
    from swiftsage.config.run import RunConfig

    cfg = compose_cfg("recipe=train", "data=tiny", "model=t5_tiny", "trainer=cpu", "logger=none",
                      "model.max_source_length=64", "model.train.batch_size=4",
                      "model.train.effective_batch_size=8", "trainer.max_steps=3",
                      "model.train.val_every_n_steps=3", f"paths.artifacts={prepared_tiny}",
                      f"paths.outputs={tmp_path}", "progress=true")  # fmt: skip
    run = RunConfig.of(cfg)
    train_run(run, tmp_path / "train")
    shown = "".join(capfd.readouterr())  # Lightning's bars write to stdout
    assert "train (optimizer steps)" in shown and "3/3" in shown
    assert "Epoch " not in shown and "/-" not in shown
