#!/usr/bin/env python3
"""Writes crates/data/tests/fixtures/rosbags-mini_cheetah.bag with Python `rosbags`, an encoder
independent of ours, so the bag reader and the ROS 1 decoder are not tested only against the
project's own writer.

    python3 -m venv /tmp/rb && /tmp/rb/bin/pip install rosbags==0.11.9
    /tmp/rb/bin/python scripts/make-rosbags-fixture.py

The values are formulas of the sample index k (200 samples at 500 Hz, starting at t = 10 s), which
crates/data/tests/it/import.rs recomputes:
- /joint_states (sensor_msgs/JointState), the Mini-Cheetah's 12 joints in REVERSED order:
  position = 0.01 j + 0.001 k, velocity = 0.5 - 0.002 j k, effort = 0.1 j - 0.0005 k,
  j the joint's index in JOINTS below (FL, FR, RL, RR; hip, thigh, calf);
- /imu (sensor_msgs/Imu): linear_acceleration = (0.1 k, -0.2, 9.81), angular_velocity =
  (0.01, 0.02 k, -0.03), orientation the identity;
- /foot_force/<FOOT> (geometry_msgs/WrenchStamped, world frame) for each foot f:
  force = (f, -f, 60 if (k + 25 f) mod 100 < 50 else 0).
Chunks are LZ4-compressed (rosbags' own LZ4 frames).
"""
from pathlib import Path

import numpy as np
from rosbags.rosbag1 import Writer
from rosbags.typesys import Stores, get_typestore

JOINTS = [
    f"{leg}_{part}_joint" for leg in ("FL", "FR", "RL", "RR") for part in ("hip", "thigh", "calf")
]
FEET = [f"{leg}_foot" for leg in ("FL", "FR", "RL", "RR")]
RATE = 500
SAMPLES = 200
START_NS = 10_000_000_000


def main() -> None:
    ts = get_typestore(Stores.ROS1_NOETIC)
    T = ts.types
    Header, Time = T["std_msgs/msg/Header"], T["builtin_interfaces/msg/Time"]
    JointState, Imu = T["sensor_msgs/msg/JointState"], T["sensor_msgs/msg/Imu"]
    Wrench, WrenchStamped = T["geometry_msgs/msg/Wrench"], T["geometry_msgs/msg/WrenchStamped"]
    Vector3, Quaternion = T["geometry_msgs/msg/Vector3"], T["geometry_msgs/msg/Quaternion"]
    out = Path(__file__).resolve().parent.parent / "crates/data/tests/fixtures/rosbags-mini_cheetah.bag"
    out.unlink(missing_ok=True)
    writer = Writer(out)
    writer.set_compression(Writer.CompressionFormat.LZ4)
    with writer:
        js = writer.add_connection("/joint_states", JointState.__msgtype__, typestore=ts)
        imu = writer.add_connection("/imu", Imu.__msgtype__, typestore=ts)
        feet = {
            f: writer.add_connection(f"/foot_force/{f}", WrenchStamped.__msgtype__, typestore=ts)
            for f in FEET
        }
        for k in range(SAMPLES):
            t = START_NS + k * 1_000_000_000 // RATE
            stamp = Time(sec=t // 1_000_000_000, nanosec=t % 1_000_000_000)
            order = list(reversed(range(len(JOINTS))))
            msg = JointState(
                header=Header(seq=k, stamp=stamp, frame_id=""),
                name=[JOINTS[j] for j in order],
                position=np.array([0.01 * j + 0.001 * k for j in order]),
                velocity=np.array([0.5 - 0.002 * j * k for j in order]),
                effort=np.array([0.1 * j - 0.0005 * k for j in order]),
            )
            writer.write(js, t, ts.serialize_ros1(msg, JointState.__msgtype__))
            zero9 = np.zeros(9)
            msg = Imu(
                header=Header(seq=k, stamp=stamp, frame_id="base"),
                orientation=Quaternion(x=0.0, y=0.0, z=0.0, w=1.0),
                orientation_covariance=zero9,
                angular_velocity=Vector3(x=0.01, y=0.02 * k, z=-0.03),
                angular_velocity_covariance=zero9,
                linear_acceleration=Vector3(x=0.1 * k, y=-0.2, z=9.81),
                linear_acceleration_covariance=zero9,
            )
            writer.write(imu, t, ts.serialize_ros1(msg, Imu.__msgtype__))
            for f, name in enumerate(FEET):
                fz = 60.0 if (k + 25 * f) % 100 < 50 else 0.0
                msg = WrenchStamped(
                    header=Header(seq=k, stamp=stamp, frame_id="world"),
                    wrench=Wrench(
                        force=Vector3(x=float(f), y=float(-f), z=fz),
                        torque=Vector3(x=0.0, y=0.0, z=0.0),
                    ),
                )
                writer.write(feet[name], t, ts.serialize_ros1(msg, WrenchStamped.__msgtype__))
    print(f"{out}: {out.stat().st_size} bytes")


if __name__ == "__main__":
    main()
