"""The trainer's library from Python: robots and their groups as `mshgnn robot --json` describes
them, `train` and `eval` as the command line runs them, the equivariance check on every element
(C3 included), and failures as `mshgnn.Error` naming the file."""

import json
import os

import pytest
from conftest import REPO, cli

import mshgnn


def test_solo_has_its_joints_feet_and_groups():
    solo = mshgnn.Robot("solo")
    assert solo.name == "solo"
    assert len(solo.joints) == 12 and len(solo.feet) == 4
    assert {"c2", "k4"} <= set(solo.groups)
    assert "solo" in mshgnn.robots()


def test_a_group_is_the_cli_robot_json_group():
    k4 = mshgnn.Robot("solo").group("k4")
    assert k4["order"] == 4 and len(k4["cayley"]) == 4 and len(k4["elements"]) == 4
    described = json.loads(cli("robot", "--robot", "solo", "--group", "k4", "--json"))
    assert k4 == described["group"]
    whole = mshgnn.Robot("solo").describe("k4")
    assert whole["joints"] == described["joints"]
    assert whole["symmetry_defect"] == pytest.approx(described["symmetry_defect"])


def test_an_unknown_robot_or_group_raises_error_naming_it():
    with pytest.raises(mshgnn.Error, match="no-such-robot"):
        mshgnn.Robot("no-such-robot")
    with pytest.raises(mshgnn.Error, match="z9"):
        mshgnn.Robot("solo").group("z9")


def test_train_returns_the_run_and_eval_gives_the_cli_metrics(tiny_config, tmp_path):
    run = mshgnn.train(tiny_config, out=tmp_path / "run", quiet=True)
    assert os.fspath(run) == os.fspath(tmp_path / "run")
    assert (tmp_path / "run" / "best.bpk").is_file()
    got = mshgnn.eval(run)
    want = json.loads(cli("eval", "--checkpoint", os.fspath(run), "--json"))
    for metric in ("lin_cos", "ang_cos", "mse", "loss"):
        assert got[metric] == pytest.approx(want[metric], rel=1e-9), metric
    assert got["test_windows"] == want["test_windows"] > 0
    assert got["data_checksum"] == want["data_checksum"]
    last = mshgnn.eval(run, weights="last")
    assert last["checkpoint"].endswith("last.bpk")


def test_train_with_the_same_seed_gives_the_same_weights(tiny_config, tmp_path):
    a = mshgnn.train(tiny_config, out=tmp_path / "a", quiet=True, seed=5)
    b = mshgnn.train(tiny_config, out=tmp_path / "b", quiet=True, seed=5)
    assert (tmp_path / "a" / "last.bpk").read_bytes() == (tmp_path / "b" / "last.bpk").read_bytes()
    assert os.fspath(a) != os.fspath(b)


def test_bad_train_and_eval_arguments_raise_naming_the_problem(tmp_path, tiny_config):
    with pytest.raises(mshgnn.Error, match="missing.toml"):
        mshgnn.train(tmp_path / "missing.toml")
    with pytest.raises(mshgnn.Error, match="no-run"):
        mshgnn.eval(tmp_path / "no-run")
    with pytest.raises(ValueError, match="best"):
        mshgnn.eval(tmp_path / "no-run", weights="worst")
    with pytest.raises(ValueError, match="threads"):
        mshgnn.train(tiny_config, out=tmp_path / "x", threads=100_000)


@pytest.mark.parametrize(
    "config, elements",
    [("com-solo-k4.toml", 4), ("com-solo-c2.toml", 2), ("check-tripod-c3.toml", 3)],
)
def test_random_weights_are_equivariant_under_every_element(config, elements):
    report = mshgnn.check_equivariance(config=REPO / "configs" / "experiments" / config, samples=4, seed=2)
    assert report["ok"] is True and report["finite"] is True
    assert len(report["per_element"]) == elements
    assert report["max_rel_error"] <= report["tolerance"]
    want = json.loads(cli("check-equivariance", "--config", f"configs/experiments/{config}",
                          "--samples", "4", "--seed", "2", "--json"))
    assert report["per_element"] == pytest.approx(want["per_element"])
    assert {k: v for k, v in report.items() if k not in ("per_element", "max_rel_error")} == {
        k: v for k, v in want.items() if k not in ("per_element", "max_rel_error")
    }


def test_a_plain_mlp_is_reported_not_equivariant_without_raising():
    report = mshgnn.check_equivariance(config=REPO / "configs" / "experiments" / "com-solo-mlp.toml", samples=4)
    assert report["ok"] is False and report["max_rel_error"] > report["tolerance"]
