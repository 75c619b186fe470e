#!/usr/bin/env python3
"""Run exported MS-HGNN ONNX files with onnxruntime and compare them with reference predictions.

Each MODEL.onnx is paired with MODEL.json beside it: {"shape": [batch, history, width],
"windows": [...], "prediction": [...]} (flat, row-major), the frozen Rust path's predictions on
those windows. The model crate's tests write such pairs:

    MSHGNN_ONNX_REFERENCE=/tmp/onnx-ref cargo test -p mshgnn-model --test it onnx
    pip install onnxruntime numpy
    python3 scripts/check-onnx.py /tmp/onnx-ref            # every pair in the folder
    python3 scripts/check-onnx.py /tmp/onnx-ref/a1-c2-ms-hgnn-contact.onnx

Prints the max abs difference per model and exits 1 when one exceeds --tolerance (default
1e-5). Not part of CI: CI runs the same comparison through tract (crates/model/tests/it/onnx.rs).
"""

import argparse
import json
import pathlib
import sys

import numpy as np
import onnxruntime as ort


def check(model: pathlib.Path) -> float:
    ref = json.loads(model.with_suffix(".json").read_text())
    x = np.asarray(ref["windows"], dtype=np.float32).reshape(ref["shape"])
    want = np.asarray(ref["prediction"], dtype=np.float32)
    session = ort.InferenceSession(str(model), providers=["CPUExecutionProvider"])
    (got,) = session.run(["prediction"], {"windows": x})
    meta = session.get_modelmeta().custom_metadata_map
    assert got.shape == (x.shape[0], len(json.loads(meta["outputs"]))), got.shape
    # Batch 1 too: the batch dimension is dynamic.
    (one,) = session.run(["prediction"], {"windows": x[:1]})
    diff = max(
        float(np.max(np.abs(got.reshape(-1) - want))),
        float(np.max(np.abs(one.reshape(-1) - want[: one.size]))),
    )
    print(
        f"{model.name}: max abs {diff:.2e} "
        f"({meta['robot']} {meta['group']} {meta['model']} {meta['task']}, "
        f"outputs {got.shape[1]})"
    )
    return diff


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("paths", nargs="+", type=pathlib.Path, help="ONNX files or folders")
    parser.add_argument("--tolerance", type=float, default=1e-5)
    args = parser.parse_args()
    models = []
    for p in args.paths:
        models.extend(sorted(p.glob("*.onnx")) if p.is_dir() else [p])
    if not models:
        print("no .onnx files given", file=sys.stderr)
        return 1
    worst = max(check(m) for m in models)
    print(f"{len(models)} models, onnxruntime {ort.__version__}: worst max abs {worst:.2e}")
    return 0 if worst <= args.tolerance else 1


if __name__ == "__main__":
    sys.exit(main())
