#!/usr/bin/env python3
"""The PyTorch side of the baselines' speed comparison (docs/performance.md, "The baselines
against PyTorch"): the reference's momentum MLP and contact CNN, built in PyTorch with the
architectures `crates/model/src/baselines/{mlp,cnn}.rs` describe, timed as `mshgnn bench`
times ours (training: forward, backward and an Adam step per batch; inference: no autograd),
on random data, on the CPU with a fixed thread count.

    python3 scripts/bench-torch-baselines.py --threads 2 --json

Needs `torch`: `pip install torch` (PyPI's wheel runs on the CPU; its CUDA packages are only
loaded, not used) or the CPU build (`--index-url https://download.pytorch.org/whl/cpu`).
`scripts/bench-vs-torch.sh` alternates it with `mshgnn bench` in one sitting. Prints one JSON
object with --json."""

import argparse
import json
import sys
import time


def mlp(torch, inputs=24, hidden=128, layers=3, outputs=6):
    """24 -> 128 x 3 (ELU) -> 6: 36,998 parameters (the reference's momentum MLP)."""
    nn = torch.nn
    mods, width = [], inputs
    for _ in range(layers):
        mods += [nn.Linear(width, hidden), nn.ELU()]
        width = hidden
    mods.append(nn.Linear(width, outputs))
    return nn.Sequential(*mods)


def cnn(torch, channels=54, history=150, feet=4):
    """Two blocks of two Conv1d (kernel 3, padding 1, ReLU), dropout 0.5, max-pool 2; then
    128 * (history / 4) -> 2048 -> 512 -> 2^feet with ReLU and dropout 0.5: 10,855,440
    parameters on Mini-Cheetah's 54 channels over 150 steps."""
    nn = torch.nn

    def block(i, o):
        return [nn.Conv1d(i, o, 3, padding=1), nn.ReLU(), nn.Conv1d(o, o, 3, padding=1), nn.ReLU(),
                nn.Dropout(0.5), nn.MaxPool1d(2)]

    flat = 128 * (history // 2 // 2)
    return nn.Sequential(
        *block(channels, 64), *block(64, 128), nn.Flatten(),
        nn.Linear(flat, 2048), nn.ReLU(), nn.Dropout(0.5),
        nn.Linear(2048, 512), nn.ReLU(), nn.Dropout(0.5),
        nn.Linear(512, 2 ** feet))


def rate(step, batch, rounds, warmup=3):
    """Samples per second over `rounds` calls of `step` after `warmup` ones."""
    for _ in range(warmup):
        step()
    start = time.perf_counter()
    for _ in range(rounds):
        step()
    return batch * rounds / (time.perf_counter() - start)


def bench(torch, name, model, x, target, loss_fn, rounds):
    opt = torch.optim.Adam(model.parameters(), lr=1e-3)

    def train_step():
        opt.zero_grad(set_to_none=True)
        loss_fn(model(x), target).backward()
        opt.step()

    model.train()
    train = rate(train_step, x.shape[0], rounds)
    model.eval()

    def infer():
        with torch.no_grad():
            model(x)

    infer_rate = rate(infer, x.shape[0], rounds)
    params = sum(p.numel() for p in model.parameters())
    return {"model": name, "params": params, "batch": x.shape[0],
            "train_samples_per_s": train, "infer_samples_per_s": infer_rate}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--mlp-batch", type=int, default=256)
    ap.add_argument("--cnn-batch", type=int, default=30)
    ap.add_argument("--rounds", type=int, default=20)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    try:
        import torch
    except ImportError:
        sys.exit("torch is not installed: pip install torch")
    torch.manual_seed(0)
    torch.set_num_threads(args.threads)
    rows = []
    m = mlp(torch)
    x = torch.randn(args.mlp_batch, 24)
    rows.append(bench(torch, "mlp", m, x, torch.randn(args.mlp_batch, 6), torch.nn.functional.mse_loss,
                      args.rounds * 25))
    c = cnn(torch)
    x = torch.randn(args.cnn_batch, 54, 150)
    y = torch.randint(0, 16, (args.cnn_batch,))
    rows.append(bench(torch, "cnn", c, x, y, torch.nn.functional.cross_entropy, args.rounds))
    report = {"torch": torch.__version__, "threads": args.threads, "rows": rows}
    if args.json:
        print(json.dumps(report))
    else:
        for r in rows:
            print(f"{r['model']}: {r['params']:,} parameters, batch {r['batch']}: training "
                  f"{r['train_samples_per_s']:,.0f} samples/s, inference {r['infer_samples_per_s']:,.0f} samples/s "
                  f"(torch {report['torch']}, {args.threads} threads)")


if __name__ == "__main__":
    main()
