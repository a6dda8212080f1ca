"""Category 4: bounded time and memory. Devices, FIFOs, folders and symlink loops where a
file is expected, for every command that reads one; huge counts; many particles and errors."""

from lib import *  # noqa: F403

CASES = []
add = CASES.append

DROP = drop_model()
SPECIALS = {
    "dev_zero": Symlink("/dev/zero"),
    "dev_urandom": Symlink("/dev/urandom"),
    "fifo": Fifo(),
    "dir": Dir(),
    "loop": Symlink("x.loop"),          # x.loop -> x (see files below)
    "dev_null": Symlink("/dev/null"),
}


def special_files(kind, name):
    files = {name: SPECIALS[kind]}
    if kind == "loop":
        # A real loop in one folder: `dir/NAME -> x.loop`, `dir/x.loop -> NAME` (a symlink's
        # target is resolved from the link's own folder).
        folder, _, base = name.rpartition("/")
        files = {name: Symlink("x.loop"), (folder + "/" if folder else "") + "x.loop": Symlink(base)}
    return files


def table_scn(path, extra=""):
    return table_model(f'table("{path}"{extra})', sim="until = 1 s", start="drop(1 m)")


for kind in SPECIALS:
    # A motion table.
    add(dict(id=f"c4.table.{kind}", cat="4", expect="refused",
             files={**special_files(kind, "t.csv"), "m.stow": table_scn("t.csv")},
             cmd=["stow", "run", "m.stow"], why="a table that is not a regular file is refused at once"))
    add(dict(id=f"c4.table_check.{kind}", cat="4", expect="clean",
             files={**special_files(kind, "t.csv"), "m.stow": table_scn("t.csv")},
             cmd=["stow", "check", "m.stow"]))
    # The scenario file itself.
    add(dict(id=f"c4.model_file.{kind}", cat="4", expect="refused", files=special_files(kind, "m.stow"),
             cmd=["stow", "check", "m.stow"], status=2))
    add(dict(id=f"c4.model_file_run.{kind}", cat="4", expect="refused", files=special_files(kind, "m.stow"),
             cmd=["stow", "run", "m.stow"], status=2))
    # An import.
    add(dict(id=f"c4.import.{kind}", cat="4", expect="refused",
             files={**special_files(kind, "lib/x.stow"), "m.stow": "use lib.x\nmodel m() { particle p { mass = 1 kg } }\n"},
             cmd=["stow", "check", "m.stow"],
             checks=([stderr_has(r"too many levels of symbolic links", "names too many levels of symbolic links"),
                      stderr_has(r"lib/x\.stow", "names lib/x.stow"), stderr_has(r"m\.stow:1:\d", "points at the `use` line")]
                     if kind == "loop" else
                     [stderr_has(r"not a (regular )?file|device|fifo|folder|directory|symbolic|loop", "says what is wrong with lib/x.stow")]
                     if kind not in ("dev_null",) else []),
             status=1 if kind == "loop" else None,
             why="an import that is a device, FIFO or folder is refused with what it is, not 'cannot find the module'"))
    # fit --reference.
    add(dict(id=f"c4.fit_reference.{kind}", cat="4", expect="refused", timeout=20,
             files={**special_files(kind, "r.csv"), "m.stow": DROP},
             cmd=["stow", "fit", "m.stow", "--reference", "r.csv", "--column", "contact", "--vary", "bag.c", "--max-evaluations", "5"],
             why="a reference that is a device or FIFO is refused at once (bounded memory, no hang)"))
    # rainflow and plot rainflow.
    add(dict(id=f"c4.rainflow.{kind}", cat="4", expect="refused", files=special_files(kind, "s.csv"),
             cmd=["stow", "rainflow", "s.csv", "--column", "x"]))
    add(dict(id=f"c4.plot_rainflow.{kind}", cat="4", expect="refused", files=special_files(kind, "s.csv"),
             cmd=["stow", "plot", "rainflow", "s.csv", "--column", "x", "-o", "p.svg"]))
    # merge inputs.
    add(dict(id=f"c4.merge_input.{kind}", cat="4", expect="refused", files=special_files(kind, "p.csv"),
             cmd=["stow", "merge", "p.csv", "-o", "m.csv"], absent=["m.csv"]))
    # hot-spot table of a fatigue block.
    add(dict(id=f"c4.hotspots.{kind}", cat="4", expect="refused",
             files={**special_files(kind, "u.csv"), "tri.csv": triangle_csv(),
                    "m.stow": tri_fatigue_model(stress="unit.load * 1 N + unit.gload * box.gload",
                                                extra='hotspots = table("u.csv")')},
             cmd=["stow", "fatigue", "m.stow"]))
# --stdlib folders with a device in place of a library file.
for kind in ("dev_zero", "fifo", "dir", "loop"):
    add(dict(id=f"c4.stdlib_dir.{kind}", cat="4", expect="refused",
             files={**special_files(kind, "sl/cargo/sand_bag.stow"), "m.stow": DROP},
             cmd=["stow", "--stdlib", "sl", "run", "m.stow"]))
    add(dict(id=f"c4.stdlib_material.{kind}", cat="4", expect="refused",
             files=special_files(kind, "sl/materials/steel_uml.stow"),
             cmd=["stow", "--stdlib", "sl", "material", "steel_uml(uts = 300 MPa)"]))
# Large regular files (sparse: no disk used): must be refused by size, not read.
for name, size in [("model_1GiB", 1 << 30), ("model_900MB", 900 * 10**6), ("model_5MiB", 5 << 20)]:
    add(dict(id=f"c4.big_file.{name}", cat="4", expect="refused", files={"m.stow": Sparse(size)},
             cmd=["stow", "check", "m.stow"],
             checks=[pred(lambda r: r.maxrss_kb < 200_000 or f"read {r.maxrss_kb // 1024} MB into memory to refuse a "
                          "model file over the 4 MiB limit", "refused by its size", kind="memory")]))
# A 900 MB data file that is one line of NUL bytes: read once (peak RSS about the file's size,
# bounded here by 1.5 times it) and refused for its line length, in a short message.
BIG_LINE_BYTES = 900 * 10**6
BIG_LINE_CHECKS = [
    pred(lambda r: r.maxrss_kb * 1024 < 1.5 * BIG_LINE_BYTES or f"peak RSS {r.maxrss_kb // 1024} MB, over 1.5 x the 900 MB file",
         "peak RSS below 1.5 x the file size", kind="memory"),
    stderr_has(r"line 1 is 900000000 bytes long; a line of a data file may have at most 1048576",
               "refuses the 900000000-byte line 1 (at most 1048576)"),
    pred(lambda r: len(r.stderr.encode()) < 1000 or f"a {len(r.stderr.encode())}-byte message", "a message under 1000 bytes",
         kind="bad-message"),
]
add(dict(id="c4.big_file.table_900MB", cat="4", expect="refused", timeout=30,
         files={"t.csv": Sparse(900 * 10**6), "m.stow": table_scn("t.csv")}, cmd=["stow", "run", "m.stow"],
         checks=BIG_LINE_CHECKS))
add(dict(id="c4.big_file.reference_900MB", cat="4", expect="refused", timeout=30,
         files={"r.csv": Sparse(900 * 10**6), "m.stow": DROP},
         cmd=["stow", "fit", "m.stow", "--reference", "r.csv", "--column", "contact", "--vary", "bag.c", "--max-evaluations", "5"],
         checks=BIG_LINE_CHECKS))
add(dict(id="c4.big_file.merge_900MB", cat="4", expect="refused", timeout=30,
         files={"p.csv": Sparse(900 * 10**6)}, cmd=["stow", "merge", "p.csv", "-o", "m.csv"],
         checks=BIG_LINE_CHECKS))
add(dict(id="c4.big_file.rainflow_900MB", cat="4", expect="refused", timeout=30,
         files={"s.csv": Sparse(900 * 10**6)}, cmd=["stow", "rainflow", "s.csv", "--column", "x"],
         checks=BIG_LINE_CHECKS))

# Huge counts on the command line.
SERIES = "t,x\n" + "".join(f"{i},{(-1) ** i * i}\n" for i in range(50))
for bins in ["100000000000", "1000000000", "18446744073709551615"]:
    add(dict(id=f"c4.rainflow_bins.{bins}", cat="4", expect="refused", files={"s.csv": SERIES},
             cmd=["stow", "rainflow", "s.csv", "--column", "x", "--bins", bins], status=2,
             why="an absurd number of bins is refused (bounded memory), not an abort"))
for bins in ["100000", "1000000"]:
    add(dict(id=f"c4.plot_rainflow_bins.{bins}", cat="4", expect="refused", files={"s.csv": SERIES},
             cmd=["stow", "plot", "rainflow", "s.csv", "--column", "x", "--bins", bins, "-o", "p.svg"], status=2))
for jobs in ["100000", "4294967295", "18446744073709551615"]:
    add(dict(id=f"c4.sweep_jobs.{jobs}", cat="4", expect="clean", files={"m.stow": DROP},
             cmd=["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=100N*s/m..500N*s/m:2", "--jobs", jobs, "-o", "s.csv"],
             why="--jobs larger than the work is clamped or refused, not 100000 threads"))
# Sweeps with enormous variant counts and no --shard.
for name, args in [("grid_1e10", ["--vary", "bag.c=100N*s/m..500N*s/m:100000", "--vary", "bag.k=1kN/m..2kN/m:100000"]),
                   ("grid_1e12", ["--vary", "bag.c=100N*s/m..500N*s/m:1000000", "--vary", "bag.k=1kN/m..2kN/m:1000000"]),
                   ("grid_overflow_u64", ["--vary", "bag.c=1N*s/m..5N*s/m:4294967296", "--vary", "bag.k=1kN/m..2kN/m:4294967296"]),
                   ("mc_1e11", ["--sample", "bag.c=uniform(100N*s/m, 500N*s/m)", "--samples", "100000000000"]),
                   ]:
    add(dict(id=f"c4.sweep_huge.{name}", cat="4", expect="refused", files={"m.stow": DROP},
             cmd=["stow", "sweep", "m.stow", "-q", *args, "-o", "s.csv"], absent=["s.csv"],
             why="a plan too large to hold is refused up front with its size (or streamed), never an allocation abort"))
# merge with corrupted variant numbers.
HDR = "variant,bag.c [N*s/m],contact.max [N],contact.rms [N],bag.floor.touchdown,bag.floor.lift_off,error\n"
ROW = ",100,4078.17,1229.09,5,4,\n"
for name, var in [("huge", "99999999999999"), ("u64max", "18446744073709551615"), ("u64max_plus", "18446744073709551616"),
                  ("i64max", "9223372036854775807"), ("float", "1e3"), ("negative", "-1"), ("spaces", " 1"), ("hex", "0x10"),
                  ("empty", "")]:
    add(dict(id=f"c4.merge_variant.{name}", cat="4", expect="refused",
             files={"a.csv": HDR + "0" + ROW, "b.csv": HDR + var + ROW},
             cmd=["stow", "merge", "a.csv", "b.csv", "-o", "m.csv"], absent=["m.csv"],
             why="a corrupted variant number is an error naming the file and line, with bounded memory"))
# Many particles, loops, errors: checking time bounded.
N = 20000
parts = "\n".join(f"    particle p{i} {{ mass = 1 g }}" for i in range(N))
springs = "\n".join(f"    spring p{i} -- p{i + 1} {{ stiffness = 1 kN/m }}" for i in range(N - 1))
BIG = f"model heap() {{\n{parts}\n{springs}\n    contact floor: p0 on shelf {{ stiffness = 1 MN/m }}\n}}\n"
add(dict(id="c4.named_particles_20000.check", cat="4", expect="runs", timeout=20, files={"m.stow": BIG},
         cmd=["stow", "check", "m.stow"],
         checks=[pred(lambda r: r.elapsed < 5 or f"checking 20,000 named particles took {r.elapsed:.1f} s", "fast check", kind="timeout")]))
add(dict(id="c4.named_particles_20000.emit_ir", cat="4", expect="clean", timeout=30,
         files={"m.stow": BIG + "vehicle g { motion = stationary }\nmount b on g { at = (0, 0, 0) m }\ncargo h = heap() in b { start = drop(1 mm) }\nsimulate { until = 1 ms }\n"},
         cmd=["stow", "emit", "--ir", "m.stow"],
         checks=[pred(lambda r: r.elapsed < 10 or f"took {r.elapsed:.1f} s", "bounded", kind="timeout")]))
N2 = 20000
uniq = "\n".join(f"param p{i} = {i} kg" for i in range(N2))
add(dict(id="c4.params_20000.check", cat="4", expect="clean", timeout=20,
         files={"m.stow": uniq + "\nmodel m() { particle q { mass = 1 kg } }\n"}, cmd=["stow", "check", "m.stow", "-q"],
         checks=[pred(lambda r: r.elapsed < 5 or f"took {r.elapsed:.1f} s", "bounded", kind="timeout")]))
ERRS = "\n".join(f"param e{i} = 1 m + 1 s" for i in range(30000))
add(dict(id="c4.many_errors.30000", cat="4", expect="refused", timeout=20, files={"m.stow": ERRS},
         cmd=["stow", "check", "m.stow"],
         checks=[pred(lambda r: r.elapsed < 10 or f"took {r.elapsed:.1f} s", "bounded", kind="timeout"),
                 pred(lambda r: len(r.stderr) < 2_000_000 or f"{len(r.stderr) // 1024} KiB of diagnostics for one repeated mistake",
                      "capped output", kind="bad-message")]))
SYN = "\n".join("param = = =" for _ in range(30000))
add(dict(id="c4.many_syntax_errors.30000", cat="4", expect="refused", timeout=20, files={"m.stow": SYN},
         cmd=["stow", "check", "m.stow", "--short"],
         checks=[pred(lambda r: r.elapsed < 10 or f"took {r.elapsed:.1f} s", "bounded", kind="timeout")]))
add(dict(id="c4.particle_array_limit", cat="4", expect="clean", timeout=20,
         files={"m.stow": "model m() {\n    particle p[100000] { mass = 1 g }\n    for i in 0..99999 {\n        spring p[i] -- p[i + 1] { stiffness = 1 kN/m }\n    }\n    contact floor: p[0] on shelf { stiffness = 1 MN/m }\n}\n"},
         cmd=["stow", "check", "m.stow"],
         checks=[pred(lambda r: r.elapsed < 10 or f"took {r.elapsed:.1f} s", "bounded", kind="timeout")]))
add(dict(id="c4.loop_limit_nested", cat="4", expect="clean", timeout=20,
         files={"m.stow": "model m() {\n    particle p[2] { mass = 1 g }\n    for i in 0..1000 {\n        for j in 0..1000 {\n            spring p[0] -- p[1] { stiffness = 1 N/m }\n        }\n    }\n    contact floor: p[0] on shelf { stiffness = 1 MN/m }\n}\n"},
         cmd=["stow", "check", "m.stow"],
         checks=[pred(lambda r: r.elapsed < 10 or f"took {r.elapsed:.1f} s", "bounded", kind="timeout")]))
add(dict(id="c4.loop_over_limit_nested", cat="4", expect="refused", timeout=20,
         files={"m.stow": "model m() {\n    particle p[2] { mass = 1 g }\n    for i in 0..100000 {\n        for j in 0..100000 {\n            spring p[0] -- p[1] { stiffness = 1 N/m }\n        }\n    }\n}\n"},
         cmd=["stow", "check", "m.stow"]))
add(dict(id="c4.array_1e9", cat="4", expect="refused", files={"m.stow": "model m() { particle p[1000000000] { mass = 1 g } }\n"},
         cmd=["stow", "check", "m.stow"]))
# Deep expressions (no stack overflow).
for name, text in [("parens_10000", "param x = " + "(" * 10000 + "1" + ")" * 10000),
                   ("unary_minus_100000", "param x = " + "- " * 100000 + "1"),
                   ("plus_chain_200000", "param x = " + " + ".join(["1"] * 200000)),
                   ("power_chain_5000", "param x = " + " ^ ".join(["1"] * 5000)),
                   ("field_chain_100000", "param x = a" + ".b" * 100000),
                   ("index_chain_50000", "param x = a" + "[0]" * 50000),
                   ("record_nest_5000", "param x = " + "{ a = " * 5000 + "1" + " }" * 5000),
                   ("else_if_5000", "param x = if 1 < 2 { 1 } " + "else if 1 < 2 { 1 } " * 5000 + "else { 2 }"),
                   ("call_nest_5000", "param x = " + "sqrt(" * 5000 + "1" + ")" * 5000),
                   ("vector_nest_3000", "param x = " + "(1, " * 3000 + "1" + ")" * 3000),
                   ("long_ident_3MB", "param " + "a" * 3_000_000 + " = 1"),
                   ("long_string_3MB", 'vehicle v { motion = table("' + "a" * 3_000_000 + '") }'),
                   ("long_number_1MB", "param x = " + "1" * 1_000_000),
                   ("long_unit_chain", "param x = 1 " + "*".join(["m"] * 20000)),
                   ("many_items_semicolons", ";".join("param a%d = 1" % i for i in range(50000)))]:
    add(dict(id=f"c4.deep.{name}", cat="4", expect="clean", timeout=20, files={"m.stow": text + "\n"},
             cmd=["stow", "check", "m.stow", "--short", "-q"],
             checks=[pred(lambda r: r.elapsed < 10 or f"took {r.elapsed:.1f} s", "bounded", kind="timeout")]))
# Import chains and cycles.
chain = {f"l{i}.stow": f"use l{i + 1}\nmodel m{i}() {{ particle p {{ mass = 1 kg }} }}\n" for i in range(30)}
chain["l30.stow"] = "model m30() { particle p { mass = 1 kg } }\n"
add(dict(id="c4.import_chain_30", cat="4", expect="refused", files=chain, cmd=["stow", "check", "l0.stow"]))
wide = {f"w{i}.stow": "".join(f"use w{j}\n" for j in range(20) if j != i) + f"model m{i}() {{ particle p {{ mass = 1 kg }} }}\n" for i in range(20)}
add(dict(id="c4.import_cycle_dense_20", cat="4", expect="refused", timeout=20, files=wide, cmd=["stow", "check", "w0.stow"],
         checks=[pred(lambda r: r.elapsed < 5 or f"took {r.elapsed:.1f} s", "bounded", kind="timeout")]))
diamond = {f"d{i}.stow": f"use d{i + 1}a\nuse d{i + 1}b\nmodel m{i}() {{ particle p {{ mass = 1 kg }} }}\n" for i in range(15)}
for i in range(1, 16):
    for s in "ab":
        diamond[f"d{i}{s}.stow"] = (f"use d{i + 1}a\nuse d{i + 1}b\n" if i < 15 else "") + f"model m{i}{s}() {{ particle p {{ mass = 1 kg }} }}\n"
add(dict(id="c4.import_diamond_15", cat="4", expect="clean", timeout=20, files=diamond, cmd=["stow", "check", "d0.stow"],
         checks=[pred(lambda r: r.elapsed < 5 or f"took {r.elapsed:.1f} s: an import diamond is loaded once per file", "bounded", kind="timeout")]))
# Motion sizes.
add(dict(id="c4.table_repeat_1e9", cat="4", expect="refused", files={"w.csv": constant_csv(), "m.stow": table_scn("w.csv", ", repeat = 1000000000")},
         cmd=["stow", "run", "m.stow"]))
add(dict(id="c4.course_very_long", cat="4", expect="refused", timeout=20,
         files={"m.stow": table_model("course(class = E, speed = 21 mph, length = 1000 km)", sim="until = 1 s")},
         cmd=["stow", "run", "m.stow"]))
add(dict(id="c4.course_cli_long", cat="4", expect="clean", timeout=20, files={},
         cmd=["stow", "course", "--class", "E", "--speed", "21mph", "--length", "100km", "-q", "-o", "c.csv"],
         checks=[pred(lambda r: r.maxrss_kb < 1_000_000 or f"{r.maxrss_kb // 1024} MB", "bounded", kind="memory")]))
# Many outputs over a long run: the size guard counts every output.
OUTS = "\n".join(f"output o{i} = bag.force * {i}" for i in range(2000))
add(dict(id="c4.many_outputs_size_guard", cat="4", expect="refused", timeout=20,
         files={"m.stow": drop_model(outputs=OUTS, sim="until = 100 s; sample = 10 kHz")}, cmd=["stow", "run", "m.stow"],
         why="2000 outputs x 1e6 samples (16 GB) are refused by the size guard"))
add(dict(id="c4.many_events_run", cat="4", expect="clean", timeout=30,
         files={"m.stow": """model ball() {
    particle p { mass = 1 g }
    contact floor: p on shelf { stiffness = 1e12 N/m; shelf_mass = 100 kg; restitution = 1 }
}
vehicle ground { motion = stationary }
mount box on ground { at = (0, 0, 0) m }
cargo b = ball() in box { start = drop(1 um) }
simulate { until = 100 s; sample = 1 s }
"""}, cmd=["stow", "run", "m.stow", "-q", "--out", "o"],
         checks=[pred(lambda r: r.maxrss_kb < 1_500_000 or f"{r.maxrss_kb // 1024} MB", "bounded", kind="memory")]))
# fit with a huge evaluation budget on a cheap problem still ends.
add(dict(id="c4.fit_budget_huge", cat="4", expect="clean", timeout=60, files={"m.stow": DROP},
         pre=[["stow", "run", "m.stow", "-q", "--out", "ref"]],
         cmd=["stow", "fit", "m.stow", "--reference", "ref/timeseries.csv", "--column", "contact", "--vary", "bag.c",
              "--max-evaluations", "18446744073709551615"]))
add(dict(id="c4.fit_budget_zero", cat="4", expect="refused", files={"m.stow": DROP},
         pre=[["stow", "run", "m.stow", "-q", "--out", "ref"]],
         cmd=["stow", "fit", "m.stow", "--reference", "ref/timeseries.csv", "--column", "contact", "--vary", "bag.c",
              "--max-evaluations", "0"]))
# Reading from stdin-like paths.
add(dict(id="c4.model_dash_stdin", cat="4", expect="clean", timeout=10, files={}, cmd=["stow", "check", "-"], stdin=DROP))
add(dict(id="c4.reference_dev_stdin", cat="4", expect="refused", timeout=10, files={"m.stow": DROP},
         cmd=["stow", "fit", "m.stow", "--reference", "/dev/stdin", "--column", "contact", "--vary", "bag.c"], stdin=""))
add(dict(id="c4.sweep_huge.mc_1e11_shard", cat="4", expect="clean", files={"m.stow": DROP},
         cmd=["stow", "sweep", "m.stow", "-q", "--sample", "bag.c=uniform(100N*s/m, 500N*s/m)", "--samples", "100000000000",
              "--shard", "1/100000000000", "-o", "s.csv"],
         why="one variant of a huge plan: bounded"))
