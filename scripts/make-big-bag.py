#!/usr/bin/env python3
"""Writes a large ROS 1 bag for docs/performance.md's import memory figure: the messages of a
simulator bag (`mshgnn simulate ... --out IN.bag`) repeated back to back until the output reaches
`--bytes`, each copy shifted by the input's length plus one sample period (header stamps and log
times both, so the clock runs on without a gap), written by Python `rosbags` with LZ4 chunks.
Every message of the simulator starts with `std_msgs/Header` (seq: u32, stamp: sec u32, nsec u32;
ROS 1 serialisation is little-endian), so the stamp is patched in the message bytes.

    python3 -m venv /tmp/rb && /tmp/rb/bin/pip install rosbags==0.11.9
    /tmp/rb/bin/python scripts/make-big-bag.py IN.bag OUT.bag --bytes 1e9

Do not commit the output.
"""
import argparse
import struct
import sys
from pathlib import Path

from rosbags.rosbag1 import Reader, Writer


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("input", type=Path)
    ap.add_argument("output", type=Path)
    ap.add_argument("--bytes", type=float, default=1e9)
    args = ap.parse_args()
    with Reader(args.input) as reader:
        conns = list(reader.connections)
        msgs = [(c.id, t, bytes(raw)) for c, t, raw in reader.messages()]
    if not msgs:
        print(f"{args.input}: no messages", file=sys.stderr)
        return 1
    times = sorted({t for _, t, _ in msgs})
    period = times[1] - times[0] if len(times) > 1 else 1_000_000
    span = times[-1] - times[0] + period
    args.output.unlink(missing_ok=True)
    writer = Writer(args.output)
    writer.set_compression(Writer.CompressionFormat.LZ4)
    copies = 0
    with writer:
        out = {
            c.id: writer.add_connection(
                c.topic, c.msgtype, msgdef=c.msgdef.data, md5sum=c.digest
            )
            for c in conns
        }
        while True:
            shift = copies * span
            for cid, t, raw in msgs:
                ns = t + shift
                data = bytearray(raw)
                struct.pack_into("<II", data, 4, ns // 1_000_000_000, ns % 1_000_000_000)
                writer.write(out[cid], ns, bytes(data))
            copies += 1
            if args.output.stat().st_size >= args.bytes:
                break
    size = args.output.stat().st_size
    print(f"{args.output}: {copies} copies of {len(msgs)} messages, {size / 1e6:.0f} MB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
