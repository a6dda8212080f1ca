#!/usr/bin/env python3
"""Checks an RPC III file against a CSV of the same data, reading the file with `rpc3-file`.

Usage:

    python3 tests/data/rpc3/check_roundtrip.py FILE.rsp DATA.csv [--exact] [--by-position]

`DATA.csv` has a header row `time,NAME1,NAME2,...`: a time column (optional) and one column
per channel, named as the channel's DESC.CHAN_n (with `--by-position`, the columns after
`time` are taken in channel order whatever their names, as in `course_imu.csv`). Every
channel of the file must have its column, with as many rows as the channel has points, and every value must agree with the
file to float32 precision:

- FLOATING_POINT files: the file's value is the CSV value rounded to float32, exactly;
- SHORT_INTEGER files: the file's value is within half a quantisation step (SCALE.CHAN_n / 2)
  of the CSV value, plus float32 rounding (rpc3-file returns float32). With `--exact` it must
  be the CSV value rounded to float32 (for a CSV of values another reader decoded).

The time column, when present, must advance by DELTA_T. The script exits 0 when everything
agrees and 1 (printing every mismatch, at most ten a channel) otherwise.

It needs the reader stow's fixtures are written with (see make_fixtures.py):

    python3 -m venv /tmp/rpc3-venv
    /tmp/rpc3-venv/bin/pip install rpc3-file==1.0.0rc6
    /tmp/rpc3-venv/bin/python tests/data/rpc3/check_roundtrip.py FILE.rsp DATA.csv
"""

from __future__ import annotations

import argparse
import csv
import sys
import warnings

import numpy as np
import rpc3

rpc3.rpc3.progressbar = False
# rpc3-file warns about every file whose last group holds fewer frames than the others, which
# MTS's description allows and stow's writer produces for most lengths.
warnings.filterwarnings("ignore", message="Partially filled last group")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("rsp")
    parser.add_argument("csv")
    parser.add_argument("--exact", action="store_true", help="SHORT_INTEGER values must match to float32 too")
    parser.add_argument("--by-position", action="store_true", help="match channels to columns by order, not name")
    arguments = parser.parse_args()

    channels, params = rpc3.read(arguments.rsp)
    with open(arguments.csv, newline="") as handle:
        rows = list(csv.reader(handle))
    header, body = rows[0], rows[1:]
    columns = {name: np.array([float(row[index]) for row in body]) for index, name in enumerate(header)}

    problems: list[str] = []
    short_integer = params.get("DATA_TYPE", "SHORT_INTEGER") == "SHORT_INTEGER"
    delta_t = float(params["DELTA_T"])
    if "time" in columns and len(columns["time"]) > 1:
        steps = np.diff(columns["time"])
        if not np.allclose(steps, delta_t, rtol=1e-6, atol=0.0):
            problems.append(f"the time column does not advance by DELTA_T = {delta_t}")

    data_columns = [name for name in header if name != "time"]
    for number, channel in enumerate(channels, 1):
        if arguments.by_position:
            name = data_columns[number - 1] if number <= len(data_columns) else None
            expected = columns.get(name) if name is not None else None
        else:
            expected = columns.get(channel.name)
        if expected is None:
            problems.append(f"channel {number} `{channel.name}` has no column in {arguments.csv}")
            continue
        found = np.asarray(channel.data)
        if len(found) != len(expected):
            problems.append(f"`{channel.name}`: {len(found)} points in the file, {len(expected)} in the CSV")
            continue
        rounded = expected.astype(np.float32).astype(np.float64)
        if short_integer and not arguments.exact:
            scale = abs(float(params[f"SCALE.CHAN_{number}"]))
            tolerance = 0.5 * scale * (1 + 1e-6) + np.abs(expected) * np.finfo(np.float32).eps
            bad = np.flatnonzero(np.abs(found.astype(np.float64) - expected) > tolerance)
        else:
            bad = np.flatnonzero(found.astype(np.float64) != rounded)
        for index in bad[:10]:
            problems.append(f"`{channel.name}` point {index}: file {found[index]!r}, CSV {expected[index]!r}")
        if len(bad) > 10:
            problems.append(f"`{channel.name}`: {len(bad) - 10} more mismatches")

    kind = "SHORT_INTEGER" if short_integer else "FLOATING_POINT"
    if problems:
        print(f"{arguments.rsp} ({kind}) disagrees with {arguments.csv}:")
        for problem in problems:
            print(f"  {problem}")
        return 1
    points = len(channels[0].data) if channels else 0
    print(f"{arguments.rsp} ({kind}, {len(channels)} channels x {points} points) agrees with {arguments.csv}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
