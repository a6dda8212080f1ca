#!/usr/bin/env python3
"""Write stow's modal data file from a Nastran SOL 103 punch file (.pch).

    python3 tools/nastran/pch_to_modal.py box.pch --units mm,t,MPa \
        --participation partfac.csv --damping 0.02 \
        --point floor_centre=1001 --point corner=1002 \
        --hotspot bolt_hole=2001:2 --hotspot weld=2002:2 -o box_modes.csv

Reads, per mode, the `$EIGENVALUE = <lambda> MODE = <k>` headers (f = sqrt(lambda)/2pi,
lambda in (rad/s)^2), the `$EIGENVECTOR` records of the named grid points (by default their
T3 component: give `=ID:T1` .. `=ID:R3` for another), and the `$ELEMENT STRESSES` records
of the named elements (`=ID:K`, the K-th value of the element's record, counted from 1
after the element id, continuation lines included). The participation factors come from a
small CSV, `mode,gamma_1,gamma_2,gamma_3`, in the model's units (the square root of its
mass unit): the MEFFMASS(PARTFAC) table of the .f06 copied out, or computed by another tool.
The punch layout read here is the one docs/modal-data.md describes; what is not known to be
that layout (complex output, SORT2) is refused rather than guessed. Values are written in
the model's own units with the units in the header, so stow converts them to SI.

Standard library only. Exit status 0 on success, 1 with a message on stderr otherwise.
"""

import argparse
import csv
import math
import re
import sys

EIGENVALUE = re.compile(r"^\$EIGENVALUE\s*=\s*(\S+)\s+MODE\s*=\s*(\d+)")
ELEMENT_TYPE = re.compile(r"^\$ELEMENT TYPE\s*=\s*(\d+)\s*(\S*)")
NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
COMPONENTS = ["T1", "T2", "T3", "R1", "R2", "R3"]
IGNORED_HEADERS = ("$TITLE", "$SUBTITLE", "$LABEL", "$SUBCASE", "$REAL OUTPUT")


class ConversionError(Exception):
    """A problem with the inputs, said in one sentence."""


class Punch:
    """The records of a punch file: per block kind and mode, each record's id and fields."""

    def __init__(self):
        self.eigenvalues = {}  # mode -> lambda
        self.records = {}  # (kind, mode) -> {id: [field, ...]}
        self.element_types = {}  # element id -> element type name

    def read(self, path):
        kind, mode, element_type, record = None, None, None, None
        with open(path, encoding="ascii", errors="replace") as punch:
            for number, line in enumerate(punch, start=1):
                # Columns 73-80 hold a sequence number, not data.
                data = line.rstrip("\r\n")[:72].rstrip()
                where = f"{path}:{number}"
                if not data:
                    continue
                if data.startswith("$"):
                    record = None
                    found = EIGENVALUE.match(data)
                    if found:
                        mode = int(found.group(2))
                        value = parse_float(found.group(1), where)
                        known = self.eigenvalues.setdefault(mode, value)
                        if known != value:
                            raise ConversionError(f"{where}: mode {mode} has two eigenvalues, {known} and {value}")
                        continue
                    found = ELEMENT_TYPE.match(data)
                    if found:
                        element_type = found.group(2) or found.group(1)
                        continue
                    if data.startswith(IGNORED_HEADERS) or data.startswith("$ "):
                        continue
                    if "OUTPUT" in data:
                        raise ConversionError(f"{where}: `{data}` is not read: only real output (`$REAL OUTPUT`) is")
                    if re.match(r"^\$[A-Z]", data):
                        # A block starts: `$EIGENVECTOR`, `$ELEMENT STRESSES`, `$SPCF`, ...
                        kind, mode, element_type = data[1:].strip(), None, None
                    continue
                if kind is None:
                    raise ConversionError(f"{where}: a data line before any `$` block header")
                if data.startswith("-CONT-"):
                    if record is None:
                        raise ConversionError(f"{where}: a `-CONT-` line without a record before it")
                    record.extend(data[6:].split())
                    continue
                if mode is None:
                    if kind in ("EIGENVECTOR", "ELEMENT STRESSES"):
                        raise ConversionError(
                            f"{where}: a `${kind}` record without a `$EIGENVALUE = ... MODE = ...` line before it "
                            "(is this a SOL 103 punch, sorted by mode (SORT1)?)"
                        )
                    record = []
                    continue
                fields = data.split()
                try:
                    ident = int(fields[0])
                except ValueError:
                    raise ConversionError(f"{where}: `{fields[0]}` is not a grid or element id") from None
                table = self.records.setdefault((kind, mode), {})
                if ident in table:
                    raise ConversionError(f"{where}: id {ident} appears twice in `${kind}` of mode {mode}")
                record = fields[1:]
                table[ident] = record
                if kind == "ELEMENT STRESSES" and element_type:
                    self.element_types[ident] = element_type
        return self

    def field(self, kind, mode, ident, position, what):
        """The float at 0-based `position` of record `ident` in block `kind` of `mode`."""
        table = self.records.get((kind, mode))
        if table is None:
            raise ConversionError(f"the punch has no `${kind}` block for mode {mode}")
        record = table.get(ident)
        if record is None:
            raise ConversionError(f"{what}: id {ident} is not in `${kind}` of mode {mode}")
        if position >= len(record):
            raise ConversionError(f"{what}: the record of {ident} in mode {mode} has {len(record)} fields, not {position + 1}")
        return parse_float(record[position], f"{what}, mode {mode}")


def parse_float(text, where):
    try:
        value = float(text)
    except ValueError:
        raise ConversionError(f"{where}: `{text}` is not a number") from None
    if not math.isfinite(value):
        raise ConversionError(f"{where}: `{text}` is not a finite number")
    return value


def named(spec, option, default_component):
    """`NAME=ID` or `NAME=ID:WHICH` of --point / --hotspot."""
    name, sep, target = spec.partition("=")
    if not sep or not NAME.match(name):
        raise ConversionError(f"{option} `{spec}`: write NAME=ID or NAME=ID:{default_component}, NAME a letter or `_`, then letters, digits and `_`")
    ident, _, which = target.partition(":")
    try:
        return name, int(ident), which or default_component
    except ValueError:
        raise ConversionError(f"{option} `{spec}`: `{ident}` is not a grid or element id") from None


def read_participation(path):
    """mode -> (gamma_1, gamma_2, gamma_3) from a CSV with those four columns."""
    with open(path, newline="", encoding="utf-8-sig") as handle:
        rows = list(csv.reader(handle))
    if not rows:
        raise ConversionError(f"{path}: empty; its header is mode,gamma_1,gamma_2,gamma_3")
    header = [cell.strip().split("[")[0].strip() for cell in rows[0]]
    wanted = ["mode", "gamma_1", "gamma_2", "gamma_3"]
    missing = [w for w in wanted if w not in header]
    if missing:
        raise ConversionError(f"{path}: no column {', '.join(missing)}; its header is mode,gamma_1,gamma_2,gamma_3")
    at = [header.index(w) for w in wanted]
    factors = {}
    for number, row in enumerate(rows[1:], start=2):
        if not any(cell.strip() for cell in row):
            continue
        if len(row) != len(header):
            raise ConversionError(f"{path}:{number}: {len(row)} cells, but the header has {len(header)}")
        try:
            mode = int(row[at[0]])
        except ValueError:
            raise ConversionError(f"{path}:{number}: `{row[at[0]]}` is not a mode number") from None
        if mode in factors:
            raise ConversionError(f"{path}:{number}: mode {mode} appears twice")
        factors[mode] = tuple(parse_float(row[i], f"{path}:{number}") for i in at[1:])
    return factors


def convert(args):
    length, mass, stress = parse_units(args.units)
    if not 0 <= args.damping < 1:
        raise ConversionError(f"--damping {args.damping}: a damping ratio is in [0, 1)")
    punch = Punch().read(args.punch)
    if not punch.eigenvalues:
        raise ConversionError(f"{args.punch}: no `$EIGENVALUE = ... MODE = ...` line: is it a SOL 103 punch?")
    participation = read_participation(args.participation)
    points = [named(spec, "--point", "T3") for spec in args.point]
    hotspots = [named(spec, "--hotspot", "") for spec in args.hotspot]
    for names, option in ((points, "--point"), (hotspots, "--hotspot")):
        seen = [name for name, _, _ in names]
        twice = sorted({n for n in seen if seen.count(n) > 1})
        if twice:
            raise ConversionError(f"{option}: {', '.join(twice)} named twice")
    modes = sorted(punch.eigenvalues)
    header = ["mode", "f [Hz]", "zeta"] + [f"gamma_{d} [{mass}^0.5]" for d in (1, 2, 3)]
    header += [f"phi:{name} [{mass}^-0.5]" for name, _, _ in points]
    header += [f"stress:{name} [{stress}/({mass}^0.5*{length})]" for name, _, _ in hotspots]
    rows = []
    for mode in modes:
        eigenvalue = punch.eigenvalues[mode]
        if eigenvalue <= 0:
            raise ConversionError(
                f"mode {mode} has the eigenvalue {eigenvalue}: a rigid-body mode; bolt the structure at its mount (SPC) and run again"
            )
        if mode not in participation:
            raise ConversionError(f"{args.participation}: no participation factors for mode {mode}")
        row = [str(mode), repr(math.sqrt(eigenvalue) / (2 * math.pi)), repr(args.damping)]
        row += [repr(g) for g in participation[mode]]
        for name, grid, component in points:
            if component not in COMPONENTS:
                raise ConversionError(f"--point {name}: `{component}` is not one of {', '.join(COMPONENTS)}")
            # A grid record is its type (`G`), then T1 T2 T3, then R1 R2 R3 on `-CONT-`.
            position = 1 + COMPONENTS.index(component)
            row.append(repr(punch.field("EIGENVECTOR", mode, grid, position, f"--point {name}")))
        for name, element, which in hotspots:
            if not which.isdigit() or int(which) < 1:
                raise ConversionError(f"--hotspot {name}: write NAME=ELEMENT:K, K the position of the stress in the element's record (from 1)")
            row.append(repr(punch.field("ELEMENT STRESSES", mode, element, int(which) - 1, f"--hotspot {name}")))
        rows.append(row)
    unused = sorted(set(participation) - set(modes))
    if unused:
        raise ConversionError(f"{args.participation}: modes {unused} are not in the punch file")
    with open(args.output, "w", newline="", encoding="utf-8") as out:
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(header)
        writer.writerows(rows)


def parse_units(text):
    parts = [p.strip() for p in text.split(",")]
    if len(parts) != 3 or not all(parts):
        raise ConversionError(f"--units `{text}`: give the model's length, mass and stress units, such as `mm,t,MPa` or `m,kg,Pa`")
    return parts


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("punch", help="the SOL 103 punch file (.pch)")
    parser.add_argument("--units", required=True, help="the model's length, mass and stress units: mm,t,MPa or m,kg,Pa")
    parser.add_argument("--participation", required=True, help="CSV mode,gamma_1,gamma_2,gamma_3 in the model's units")
    parser.add_argument("--damping", type=float, required=True, help="the damping ratio of every mode")
    parser.add_argument("--point", action="append", default=[], help="NAME=GRID or NAME=GRID:T3, a contact point")
    parser.add_argument("--hotspot", action="append", default=[], help="NAME=ELEMENT:K, a hot spot: the K-th stress of the element's record")
    parser.add_argument("-o", "--output", required=True, help="the modal CSV to write")
    args = parser.parse_args(argv)
    try:
        convert(args)
    except (ConversionError, OSError) as error:
        print(f"pch_to_modal: {error}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
