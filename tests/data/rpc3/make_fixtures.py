#!/usr/bin/env python3
"""Writes the RPC III fixtures of `src/data/rpc3` with an independent implementation.

The files here are the reader's independent truth: they are written by the Python package
`rpc3-file` (Andreas Martin, BSD-2-Clause), not by stow. The Rust tests in
`src/data/rpc3/tests.rs` recompute the same known values (same formulas, below) and check
that stow reads every file back to them.

Regenerate (from the repository root):

    python3 -m venv /tmp/rpc3-venv
    /tmp/rpc3-venv/bin/pip install rpc3-file==1.0.0rc6
    /tmp/rpc3-venv/bin/python tests/data/rpc3/make_fixtures.py

The output is deterministic except for the `DATE` keyword `rpc3-file` stamps into every
header (the tests do not read it).

What each file holds (channel name, unit: values; `i` is the 0-based point index):

- `mixed_f32.rsp`, `mixed_i16.rsp`: DELTA_T 0.002, 1500 points, PTS_PER_FRAME =
  PTS_PER_GROUP = 512, so 3 frames and a last frame padded by 36 points.
  `ramp` (m/s^2): 0.25 i - 100; `sine` (deg/s): 50 sin(2 pi 5 i DELTA_T);
  `steps` (g): (i mod 7) - 3.
- `frames_i16.rsp`: DELTA_T 0.0005, 2500 points, PTS_PER_FRAME 256 and PTS_PER_GROUP 1024
  (4 frames a group; rpc3-file's `extra_params` override), so 10 frames in 3 groups, the
  last group holding 2 frames of which the second is partly padded.
  `rate` (rad/s): 0.001 i - 1.25; `limits` (g): +8, -8, 0 repeating, so the int16 codes hit
  +32752 and -32752, the full scale rpc3-file (and the MTS description) use.
- `one_point_f32.rsp`: DELTA_T 0.01, one point, `single` (N): 42.5.
- `no_samples_f32.rsp`: like `mixed_f32.rsp` but 1000 points and without the (non-MTS)
  `SAMPLES` keyword, so a reader sees FRAMES x PTS_PER_FRAME = 1024 points, the last 24
  being rpc3-file's padding (the last value repeated).
- `course_imu_f32.rsp`, `course_imu_i16.rsp`, `course_imu.csv`: the course of
  `models/data/course_e_21mph.csv` (31.956 s at 1 kHz) in an IMU layout: GYRO_X, GYRO_Y,
  GYRO_Z (rad/s, the CSV's wx wy wz) and ACC_X, ACC_Y, ACC_Z (m/s^2, the specific force fx
  fy fz), DELTA_T 0.001. The CSV (`time,wx,wy,wz,ax,ay,az`) holds the float32-rounded values
  written in their shortest float32 form, so it and `course_imu_f32.rsp` carry the same
  numbers exactly.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import rpc3

HERE = Path(__file__).resolve().parent
REPOSITORY = HERE.parents[2]
COURSE_CSV = REPOSITORY / "models" / "data" / "course_e_21mph.csv"

# rpc3-file prints a progress bar by default.
rpc3.rpc3.progressbar = False


def channel(name: str, unit: str, dt: float, values) -> rpc3.Channel:
    return rpc3.Channel(name=name, unit=unit, dt=dt, data=np.asarray(values, dtype=np.float64))


def mixed(points: int) -> list[rpc3.Channel]:
    dt = 0.002
    index = range(points)
    return [
        channel("ramp", "m/s^2", dt, [0.25 * i - 100.0 for i in index]),
        # math.sin is the C library's sin, the same function Rust's f64::sin calls on Linux.
        channel("sine", "deg/s", dt, [50.0 * math.sin(2.0 * math.pi * 5.0 * i * dt) for i in index]),
        channel("steps", "g", dt, [float(i % 7 - 3) for i in index]),
    ]


def write(name: str, channels: list[rpc3.Channel], datatype: type, **options) -> None:
    rpc3.write(str(HERE / name), channels, datatype=datatype, overwrite=True, **options)


def main() -> None:
    write("mixed_f32.rsp", mixed(1500), float, pts_per_group=512)
    write("mixed_i16.rsp", mixed(1500), int, pts_per_group=512)

    dt = 0.0005
    points = 2500
    pattern = (8.0, -8.0, 0.0)
    frames = [
        channel("rate", "rad/s", dt, [0.001 * i - 1.25 for i in range(points)]),
        channel("limits", "g", dt, [pattern[i % 3] for i in range(points)]),
    ]
    # rpc3-file writes PTS_PER_FRAME = PTS_PER_GROUP; its extra_params override the header
    # keywords its data writer lays the groups out by, giving 4 frames of 256 points a group.
    write(
        "frames_i16.rsp",
        frames,
        int,
        pts_per_group=1024,
        extra_params={"PTS_PER_FRAME": 256, "FRAMES": math.ceil(points / 256)},
    )

    write("one_point_f32.rsp", [channel("single", "N", 0.01, [42.5])], float)
    write("no_samples_f32.rsp", mixed(1000), float, pts_per_group=512, omit_samples_param=True)

    write_course()


def write_course() -> None:
    with COURSE_CSV.open(newline="") as handle:
        rows = list(csv.DictReader(handle))
    dt = 0.001
    columns = {name: np.array([float(row[name]) for row in rows], dtype=np.float32)
               for name in ("wx", "wy", "wz", "fx", "fy", "fz")}
    layout = [
        ("GYRO_X", "rad/s", "wx"), ("GYRO_Y", "rad/s", "wy"), ("GYRO_Z", "rad/s", "wz"),
        ("ACC_X", "m/s^2", "fx"), ("ACC_Y", "m/s^2", "fy"), ("ACC_Z", "m/s^2", "fz"),
    ]
    # float32 values given as float64 arrays: the float32 file stores them exactly, the int16
    # file quantises them, and the CSV prints them in their shortest float32 form.
    channels = [channel(name, unit, dt, columns[source].astype(np.float64)) for name, unit, source in layout]
    write("course_imu_f32.rsp", channels, float)
    write("course_imu_i16.rsp", channels, int)

    with (HERE / "course_imu.csv").open("w", newline="") as handle:
        handle.write("time,wx,wy,wz,ax,ay,az\n")
        for i in range(len(rows)):
            cells = [f"{i * dt:.3f}"]
            cells += [str(columns[source][i]) for source in ("wx", "wy", "wz", "fx", "fy", "fz")]
            handle.write(",".join(cells) + "\n")


if __name__ == "__main__":
    main()
