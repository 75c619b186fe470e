#!/usr/bin/env python3
"""The Python side of docs/performance.md's import benchmark: reads a simulator bag
(`mshgnn simulate ... --out X.bag`, the topics of docs/importing.md#the-simulators-logs) with
Python `rosbags`, deserialises every message on the topics configs/imports/sim-bag.toml maps,
and gathers the same fields into numpy arrays (header stamps in ns; q, dq, tau in the order of
the first message's joint names; IMU acceleration, angular velocity, orientation; each foot's
force; the contact flags), so both sides do the work `mshgnn import` must do before resampling.

    python3 -m venv /tmp/rb && /tmp/rb/bin/pip install rosbags==0.11.9
    /tmp/rb/bin/python scripts/bench-rosbags.py X.bag [--repeat 3] [--json]

It prints the best wall time of `--repeat` runs, messages/s and MB/s (file bytes / time).
The types come from the definitions the bag carries (rosbags' AnyReader), as ours do.
"""
import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np
from rosbags.highlevel import AnyReader

TOPICS = ("/joint_states", "/imu", "/foot_contact")
FORCE_PREFIX = "/foot_force/"


def stamp_ns(msg) -> int:
    return msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec


def read(path: Path) -> tuple[int, dict]:
    """Reads every mapped message of `path`; returns the message count and the arrays."""
    js_t, q, dq, tau = [], [], [], []
    imu_t, acc, omega, quat = [], [], [], []
    force_t, force = {}, {}
    contact_t, contact = [], []
    order = None
    count = 0
    with AnyReader([path]) as reader:
        conns = [
            c for c in reader.connections if c.topic in TOPICS or c.topic.startswith(FORCE_PREFIX)
        ]
        for conn, _, raw in reader.messages(connections=conns):
            msg = reader.deserialize(raw, conn.msgtype)
            count += 1
            topic = conn.topic
            if topic == "/joint_states":
                if order is None:
                    order = np.argsort(np.array(msg.name))
                js_t.append(stamp_ns(msg))
                q.append(msg.position[order])
                dq.append(msg.velocity[order])
                tau.append(msg.effort[order])
            elif topic == "/imu":
                imu_t.append(stamp_ns(msg))
                a, w, o = msg.linear_acceleration, msg.angular_velocity, msg.orientation
                acc.append((a.x, a.y, a.z))
                omega.append((w.x, w.y, w.z))
                quat.append((o.x, o.y, o.z, o.w))
            elif topic == "/foot_contact":
                contact_t.append(stamp_ns(msg))
                contact.append(np.asarray(msg.contact, dtype=np.float64))
            else:
                f = msg.wrench.force
                force_t.setdefault(topic, []).append(stamp_ns(msg))
                force.setdefault(topic, []).append((f.x, f.y, f.z))
    arrays = {
        "joint_t": np.asarray(js_t, dtype=np.int64),
        "q": np.asarray(q),
        "dq": np.asarray(dq),
        "tau": np.asarray(tau),
        "imu_t": np.asarray(imu_t, dtype=np.int64),
        "imu_acc": np.asarray(acc),
        "imu_omega": np.asarray(omega),
        "orientation": np.asarray(quat),
        "contact_t": np.asarray(contact_t, dtype=np.int64),
        "contact": np.asarray(contact),
    }
    for topic in force:
        arrays[f"force_t{topic}"] = np.asarray(force_t[topic], dtype=np.int64)
        arrays[f"force{topic}"] = np.asarray(force[topic])
    return count, arrays


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("bag", type=Path)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    size = args.bag.stat().st_size
    best = float("inf")
    for _ in range(max(1, args.repeat)):
        start = time.perf_counter()
        count, arrays = read(args.bag)
        best = min(best, time.perf_counter() - start)
    out = {
        "file": str(args.bag),
        "bytes": size,
        "messages": count,
        "samples": int(arrays["joint_t"].shape[0]),
        "seconds": best,
        "messages_per_s": count / best,
        "mb_per_s": size / 1e6 / best,
    }
    if args.json:
        print(json.dumps(out))
    else:
        print(
            f"{out['file']}: {count} messages, {size / 1e6:.1f} MB in {best:.3f} s (best of "
            f"{args.repeat}): {out['messages_per_s']:.0f} messages/s, {out['mb_per_s']:.1f} MB/s"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
