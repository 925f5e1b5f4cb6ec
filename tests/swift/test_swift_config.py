"""Every model/, trainer/ and logger/ option composes; the defaults are the paper's."""

import pytest
import torch
from hydra.errors import ConfigCompositionException
from hydra.utils import instantiate
from lightning import Trainer

from helpers.paths import CONF
from helpers.tiers import COMPOSES_EVERY_OPTION
from recipes.train import train_run
from swiftsage.errors import ConfigError
from swiftsage.llm.credentials import REDACTED, redact_secrets
from swiftsage.swift.backbone import ModelLoadError, Pretrained, ScratchT5
from swiftsage.swift.loggers import RunLogger
from swiftsage.swift.training import world_size


def options(group: str) -> list[str]:
    return sorted(p.stem for p in (CONF / group).glob("*.yaml"))


def test_the_groups_offer_the_documented_options():
    assert options("model") == [
        "flan_t5_base",
        "flan_t5_large",
        "flan_t5_small",
        "swift_sw",
        "t5_tiny",
    ]
    assert options("trainer") == ["cpu", "ddp", "gpu"]
    assert options("logger") == ["csv", "none", "wandb"]


@COMPOSES_EVERY_OPTION
@pytest.mark.parametrize("option", options("model"))
def test_every_model_option_composes_and_builds_its_backbone(compose_cfg, option):
    cfg = compose_cfg("recipe=train", f"model={option}")
    assert cfg.model.name == option
    backbone = instantiate(cfg.model.backbone)
    assert isinstance(backbone, ScratchT5 if option == "t5_tiny" else Pretrained)
    optimizer = instantiate(cfg.model.optimizer)
    assert optimizer.func.__name__ == "AdamW"
    assert cfg.model.train.effective_batch_size % cfg.model.train.batch_size == 0


@COMPOSES_EVERY_OPTION
@pytest.mark.parametrize("option", options("trainer"))
def test_every_trainer_option_composes_to_a_lightning_trainer(compose_cfg, option):
    cfg = compose_cfg("recipe=train", f"trainer={option}")
    assert cfg.trainer._target_ == "lightning.Trainer"
    assert cfg.trainer.max_steps == 500
    if option == "cpu":
        trainer = instantiate(cfg.trainer, logger=False, enable_checkpointing=False)
        assert isinstance(trainer, Trainer) and trainer.max_steps == 500


@COMPOSES_EVERY_OPTION
@pytest.mark.parametrize("option", options("logger"))
def test_every_logger_option_composes(compose_run, option, tmp_path):
    overrides = ["recipe=train", f"logger={option}"]
    if option == "wandb":
        overrides.append("logger.mode=disabled")
    run_logger = RunLogger.from_config(compose_run(*overrides).logger, tmp_path)
    expected = {"csv": "CSVLogger", "wandb": "WandbLogger", "none": "NoneType"}[option]
    assert type(run_logger.logger).__name__ == expected


def test_the_defaults_are_the_papers(compose_cfg):
    cfg = compose_cfg("recipe=train")
    model = cfg.model
    assert model.name == "flan_t5_large"
    assert model.backbone.name_or_path == "google/flan-t5-large"
    assert (model.optimizer.lr, model.optimizer.eps) == (1e-4, 1e-6)
    assert model.scheduler._target_ == "transformers.get_constant_schedule"
    assert model.train.effective_batch_size == 128 and model.train.val_every_n_steps == 100
    assert (model.max_source_length, model.max_target_length) == (1024, 16)
    assert (model.generation.num_beams, model.generation.num_return_sequences) == (5, 5)
    assert cfg.trainer.max_steps == 500 and cfg.trainer.precision == "bf16-mixed"
    assert cfg.recipe.resume is False


def test_the_released_checkpoint_is_v4_k10_and_evaluate_only(compose_run, tmp_path):
    run = compose_run("recipe=train", "model=swift_sw", f"paths.artifacts={tmp_path}")
    assert run.model.backbone["name_or_path"] == "yuchenlin/swift_sw"
    assert (run.model.trained_for.format, run.model.trained_for.k) == ("v4", 10)
    with pytest.raises(ConfigError, match="evaluation only"):
        train_run(run, tmp_path / "out")


def test_a_gpu_trainer_without_a_gpu_says_to_use_the_cpu(compose_run, tmp_path, monkeypatch):
    monkeypatch.setattr(torch.cuda, "is_available", lambda: False)
    run = compose_run("recipe=train", "model=t5_tiny", "trainer=gpu", f"paths.artifacts={tmp_path}")
    with pytest.raises(ConfigError, match="trainer=cpu"):
        train_run(run, tmp_path / "out")


@pytest.mark.parametrize(
    "override", ["model.train.batchsize=4", "trainer.max_step=3", "model.lr=1"]
)
def test_typos_fail_at_composition(compose_cfg, override):
    with pytest.raises(ConfigCompositionException):
        compose_cfg("recipe=train", override)


@pytest.mark.parametrize(
    ("override", "named"),
    [
        ("model.max_source_length=long", "max_source_length"),
        ("model.generation.num_beams=[5]", "num_beams"),
        ("model.train.batch_size=eight", "batch_size"),
        ("model.trainable=perhaps", "trainable"),
        ("model.trained_for.k=ten", "k"),
    ],
)
def test_the_model_schema_refuses_unknown_keys_and_wrong_types(compose_cfg, override, named):
    models = ["model=swift_sw"] if "trained_for" in override else []
    with pytest.raises(ConfigCompositionException) as err:
        compose_cfg("recipe=train", *models, override)
    assert named in f"{err.value} {err.value.__cause__}"


def test_a_model_that_cannot_be_loaded_names_itself_and_the_offline_option(monkeypatch):
    monkeypatch.setenv("HF_HUB_OFFLINE", "1")
    with pytest.raises(ModelLoadError, match=r"google/flan-t5-small.*model=t5_tiny"):
        Pretrained("google/flan-t5-small").load(None)


def test_the_artifact_name_ignores_per_device_batch_but_not_the_learning_rate(compose_run):
    base = ("recipe=train", "data=tiny", "model=t5_tiny", "trainer=cpu")

    def swift_dir(*overrides):
        return compose_run(*base, *overrides).swift

    same = swift_dir()
    assert swift_dir("model.train.batch_size=2", "trainer=gpu") == same
    assert swift_dir("model.generation.num_beams=9") == same
    assert swift_dir("model.optimizer.lr=0.01") != same
    assert swift_dir("trainer.max_steps=7") != same
    assert swift_dir("data.k=3") != same


def test_secrets_are_removed_from_the_logged_config():
    cfg = {
        "llm": {"api_key": "sk-1", "max_new_tokens": 16},
        "hf_token": "x",
        "tags": [{"password": "p"}],
    }
    assert redact_secrets(cfg) == {
        "llm": {"api_key": REDACTED, "max_new_tokens": 16},
        "hf_token": REDACTED,
        "tags": [{"password": REDACTED}],
    }


@pytest.mark.parametrize(
    ("trainer", "expected"),
    [
        ({"accelerator": "cpu", "devices": 1}, 1),
        ({"accelerator": "cpu", "devices": 3, "num_nodes": 2}, 6),
        ({"accelerator": "gpu", "devices": [0, 2]}, 2),
        ({"accelerator": "gpu", "devices": "0,1,3"}, 3),
        ({"accelerator": "cpu", "devices": "auto"}, 1),
    ],
)
def test_world_size_counts_devices_like_lightning(trainer, expected):
    assert world_size(trainer) == expected
