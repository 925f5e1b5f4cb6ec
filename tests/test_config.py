"""Every option of the data/ and env/ groups composes; mistakes fail at composition."""

from pathlib import Path

import pytest
from hydra.errors import ConfigCompositionException, MissingConfigException

CONF = Path(__file__).resolve().parents[1] / "conf"


def options(group: str) -> list[str]:
    return sorted(p.stem for p in (CONF / group).glob("*.yaml"))


@pytest.mark.parametrize("option", options("data"))
def test_every_data_option_composes(compose_cfg, option):
    cfg = compose_cfg(f"data={option}")
    assert cfg.data.name == option
    assert cfg.data.k >= 1


@pytest.mark.parametrize("option", options("env"))
def test_every_env_option_composes(compose_cfg, option):
    cfg = compose_cfg(f"env={option}")
    assert cfg.env.num_workers >= 1


def test_defaults_are_the_papers(compose_cfg):
    cfg = compose_cfg()
    assert cfg.data.k == 10 and cfg.data.format == "v4"
    assert cfg.data.simplifications == ""
    assert dict(cfg.data.splits) == {"train": None, "dev": 10}
    assert cfg.data.downsample.variation_caps["3-3"] == 100
    assert all(cfg.data.downsample.variation_caps[t] == 50 for t in ("9-1", "9-2", "10-2"))
    assert cfg.env.simplifications == "easy" and cfg.env.step_limit == 300


@pytest.mark.parametrize(
    "override",
    ["data.kk=3", "data.format=v5", "env.num_workers=two", "data.k=ten", "env.stepLimit=3"],
)
def test_typos_and_wrong_types_fail_at_composition(compose_cfg, override):
    with pytest.raises(ConfigCompositionException):
        compose_cfg(override)


def test_unknown_option_lists_the_available_ones(compose_cfg):
    with pytest.raises(MissingConfigException, match="paper"):
        compose_cfg("data=nope")
