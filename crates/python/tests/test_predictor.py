"""The mshgnn Python package: predictions equal `mshgnn predict`'s CSV on a tiny trained run,
shapes and names are the run's, and bad input raises OSError or ValueError with the library's
message.

Run by scripts/python-tests.sh, which builds the wheel and the `mshgnn` binary (MSHGNN_BIN);
the fixtures are conftest.py's."""

import csv
import json
import shutil

import numpy as np
import pytest
from conftest import REPO, cli

import mshgnn


def store_windows(store, predictor):
    """Per sequence, the store's windows in the predictor's column order, keyed by end sample."""
    manifest = json.loads((store / "manifest.json").read_text())
    wanted = []
    for name in predictor.input_columns:
        channel = name.split(".")[0]
        if channel not in wanted:
            wanted.append(channel)
    channels = {c["name"]: c for c in manifest["channels"]}
    cols = np.concatenate(
        [np.arange(channels[c]["offset"], channels[c]["offset"] + channels[c]["columns"]) for c in wanted]
    )
    assert len(cols) == predictor.width
    h = predictor.history
    out = {}
    for seq in manifest["sequences"]:
        inputs = np.load(store / seq["file"])["inputs"][:, cols].astype(np.float32)
        ends = list(range(h - 1, len(inputs)))
        out[seq["name"]] = (ends, np.stack([inputs[k - h + 1 : k + 1] for k in ends]))
    return out


def test_predictions_equal_the_cli_predict_csv(trained, tmp_path):
    run, store = trained
    p = mshgnn.Predictor(str(run))
    cli("predict", "--checkpoint", str(run), "--input", str(store), "--out", str(tmp_path / "p.csv"))
    with open(tmp_path / "p.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    names = [c["name"] for c in p.columns]
    assert [h.split(" [")[0] for h in header[3:]] == names
    cli_rows = {(r[0], int(r[1])): np.array([float(v) for v in r[3:]]) for r in body}
    compared = 0
    for name, (ends, windows) in store_windows(store, p).items():
        got = p.predict(windows)
        assert got.dtype == np.float32 and got.shape == (len(ends), p.n_out)
        for k, row in zip(ends, got):
            np.testing.assert_allclose(row, cli_rows[(name, k)], rtol=1e-5, atol=1e-6)
            compared += 1
    assert compared == len(body)


def test_a_shipped_model_predicts_what_the_cli_predicts(trained, tmp_path):
    """models/solo-com-k4 on the tiny run's store (the same robot, inputs and rate)."""
    _, store = trained
    model = REPO / "models" / "solo-com-k4"
    p = mshgnn.load(model)
    cli("predict", "--checkpoint", str(model), "--input", str(store), "--out", str(tmp_path / "p.csv"))
    with open(tmp_path / "p.csv", newline="") as f:
        body = list(csv.reader(f))[1:]
    cli_rows = {(r[0], int(r[1])): np.array([float(v) for v in r[3:]]) for r in body}
    compared = 0
    for name, (ends, windows) in store_windows(store, p).items():
        for k, row in zip(ends, p.predict(windows)):
            np.testing.assert_allclose(row, cli_rows[(name, k)], rtol=1e-5, atol=1e-5)
            compared += 1
    assert compared == len(body) > 0


def test_input_shape_and_names_are_the_runs(trained):
    run, _ = trained
    p = mshgnn.load(run)
    assert p.input_shape == (p.history, p.width)
    assert p.input_names == p.input_columns
    assert p.output_names == [c["name"] for c in p.columns]
    assert p.output_units == [c["unit"] for c in p.columns]


def test_names_shapes_and_one_window_without_a_batch_axis(trained):
    run, _ = trained
    p = mshgnn.Predictor(run)
    assert p.history == 1 and p.window_len == p.history * p.width
    assert p.input_columns[0].startswith("q.") and len(p.input_columns) == p.width
    assert p.columns[0] == {"name": "momentum.lin_x", "unit": "kg m/s", "frame": "base"}
    assert p.columns[3]["unit"] == "kg m^2/s"
    rng = np.random.default_rng(0)
    batch = rng.uniform(-1, 1, size=(4, p.history, p.width)).astype(np.float32)
    many = p.predict(batch)
    assert many.shape == (4, p.n_out) and many.dtype == np.float32
    one = p.predict(batch[2])
    assert one.shape == (1, p.n_out)
    np.testing.assert_allclose(one[0], many[2], rtol=1e-6)
    # A strided (non-contiguous) view is read as its values.
    wide = np.zeros((4, p.history, 2 * p.width), dtype=np.float32)
    wide[:, :, ::2] = batch
    np.testing.assert_array_equal(p.predict(wide[:, :, ::2]), many)


def test_a_missing_run_raises_oserror_naming_it(tmp_path):
    missing = tmp_path / "no-such-run"
    with pytest.raises(OSError, match="no-such-run"):
        mshgnn.Predictor(missing)


def test_a_changed_run_file_raises_oserror_naming_it(trained, tmp_path):
    run, _ = trained
    copy = tmp_path / "run"
    shutil.copytree(run, copy)
    with open(copy / "config.toml", "a") as f:
        f.write("\n# edited\n")
    with pytest.raises(OSError, match="config.toml"):
        mshgnn.Predictor(copy)


def test_bad_arrays_raise_valueerror(trained):
    run, _ = trained
    p = mshgnn.Predictor(run)
    with pytest.raises(ValueError, match="expected"):
        p.predict(np.zeros((2, p.history, p.width + 1), dtype=np.float32))
    with pytest.raises(ValueError, match="expected"):
        p.predict(np.zeros((0, p.history, p.width), dtype=np.float32))
    with pytest.raises(ValueError, match=r"float32 numpy array of shape \[batch, 1, .*got a float64 array"):
        p.predict(np.zeros((1, p.history, p.width), dtype=np.float64))
    with pytest.raises(ValueError, match="got a list"):
        p.predict([[0.0] * p.width])
    nan = np.zeros((2, p.history, p.width), dtype=np.float32)
    nan[1, 0, 0] = np.nan
    with pytest.raises(ValueError, match="window 1"):
        p.predict(nan)
