"""Category 5: files. Result sets written whole or not at all, signals while writing, output
paths that name an input, a device, a FIFO, a folder or a symlink, missing output folders
found only after the work, and `merge` of shards that are not one study."""

from lib import *  # noqa: F403

CASES = []
add = CASES.append

DROP = drop_model()
LONG = drop_model(sim="until = 3000 s; sample = 1 kHz")            # ~2 s of work, an 80 MB timeseries
SLOW = drop_model(sim="until = 12 s; sample = 10 Hz; max_step = 10 us")   # ~1 s of work, small results
OLD = [["stow", "run", "m.stow", "-q", "--out", "o"]]
OLDSET = ["o/timeseries.csv", "o/events.csv", "o/summary.json"]

# --- run --out DIR: whole or not at all. -------------------------------------------------------
for blocker in ("summary.json", "events.csv", "timeseries.csv"):
    others = [f"o/{f}" for f in ("timeseries.csv", "events.csv", "summary.json") if f != blocker]
    add(dict(id=f"c5.out_half_write.{blocker}_is_a_folder", cat="5", expect="no-loss", files={"m.stow": DROP},
             pre=OLD + [["python3", "-c", f"import os;os.remove('o/{blocker}');os.mkdir('o/{blocker}')"]],
             cmd=["stow", "run", "m.stow", "-q", "--set", "height=80mm", "--out", "o"], protect=others,
             why="when one file of the set cannot be written, none is replaced (the old results stay together)"))
add(dict(id="c5.out_model_error_keeps_old", cat="5", expect="no-loss", files={"m.stow": DROP}, pre=OLD,
         cmd=["stow", "run", "m.stow", "-q", "--set", "bag.ratio=2", "--out", "o"], protect=OLDSET))
add(dict(id="c5.out_run_failure_keeps_old", cat="5", expect="no-loss", files={"m.stow": DROP}, pre=OLD,
         cmd=["stow", "run", "m.stow", "-q", "--set", "bag.k=1e308N/m", "--out", "o"], protect=OLDSET))
add(dict(id="c5.out_keeps_user_files", cat="5", expect="runs", files={"m.stow": DROP, "o/notes.txt": "mine\n"},
         cmd=["stow", "run", "m.stow", "-q", "--out", "o"], protect=["o/notes.txt"]))
add(dict(id="c5.out_is_a_regular_file", cat="5", expect="refused", files={"m.stow": DROP, "o": "not a folder\n"},
         cmd=["stow", "run", "m.stow", "-q", "--out", "o"], protect=["o"], status=2))
add(dict(id="c5.out_is_a_fifo", cat="5", expect="refused", files={"m.stow": DROP, "o": Fifo()},
         cmd=["stow", "run", "m.stow", "-q", "--out", "o"], protect=["o"], status=2))
add(dict(id="c5.out_disk_full", cat="5", expect="no-loss", files={"m.stow": LONG}, pre=OLD, fsize=5_000_000, timeout=30,
         cmd=["stow", "run", "m.stow", "-q", "--out", "o"], protect=OLDSET,
         why="a full disk (EFBIG after 5 MB) is an IO error; the old results stay and no temporary file is left"))
add(dict(id="c5.sweep_disk_full", cat="5", expect="no-loss", files={"m.stow": DROP, "s.csv": "old\n"}, fsize=100,
         cmd=["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=100N*s/m..500N*s/m:20", "-o", "s.csv"], protect=["s.csv"]))

# --- Signals. ----------------------------------------------------------------------------------
# A signal sent while the results are written (a temporary `.NAME.XXXXXX.tmp` exists): exit 130,
# "interrupted", the previous files byte-identical and no temporary left.
INTERRUPTED = [pred(lambda r: r.signal_sent or "the signal was never sent: no temporary `.*.tmp` was seen",
                    "the signal is sent during the write", kind="file-loss"),
               pred(lambda r: r.rc == 130 or f"exit {r.rc}, expected 130", "exit 130", kind="bad-message"),
               stderr_has(r"interrupted", "says it was interrupted")]
for sig in ("TERM", "HUP", "INT"):
    add(dict(id=f"c5.signal_{sig}.while_writing", cat="5", expect="no-loss", files={"m.stow": LONG}, pre=OLD, timeout=40,
             cmd=["stow", "run", "m.stow", "-q", "--out", "o"], protect=OLDSET,
             signal={"sig": sig, "when": "o/.*.tmp"},    # stow's temporaries are `.NAME.XXXXXX.tmp`
             checks=INTERRUPTED,
             why=f"SIG{sig} while the results are written: the old results stay and no temporary file is left"))
    add(dict(id=f"c5.signal_{sig}.while_running", cat="5", expect="no-loss", files={"m.stow": LONG}, pre=OLD, timeout=40,
             cmd=["stow", "run", "m.stow", "-q", "--out", "o"], protect=OLDSET, signal={"sig": sig, "after": 0.5}))
add(dict(id="c5.signal_TERM.course_while_writing", cat="5", expect="no-loss", files={"c.csv": "old\n"}, timeout=40,
         cmd=["stow", "course", "--class", "E", "--speed", "21mph", "--length", "5km", "-q", "-o", "c.csv"],
         protect=["c.csv"], signal={"sig": "TERM", "when": ".c.csv.*.tmp"}, checks=INTERRUPTED))
add(dict(id="c5.signal_TERM.sweep_while_running", cat="5", expect="no-loss", files={"m.stow": SLOW, "s.csv": "old\n"}, timeout=40,
         cmd=["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=100N*s/m..500N*s/m:4", "-o", "s.csv"],
         protect=["s.csv"], signal={"sig": "TERM", "after": 0.5}))
add(dict(id="c5.signal_TERM.report_while_running", cat="5", expect="no-loss", files={"m.stow": LONG, "r.html": "old\n"}, timeout=60,
         cmd=["stow", "report", "m.stow", "-q", "-o", "r.html"], protect=["r.html"], signal={"sig": "TERM", "after": 0.5}))

# --- Output paths that name an input. ----------------------------------------------------------
add(dict(id="c5.sweep_out_is_the_model", cat="5", expect="refused", files={"m.stow": DROP},
         cmd=["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=100N*s/m..500N*s/m:2", "-o", "m.stow"], protect=["m.stow"],
         why="`-o` naming the scenario itself is refused: the model is not overwritten with CSV"))
add(dict(id="c5.sweep_out_is_the_model_other_spelling", cat="5", expect="refused", files={"m.stow": DROP, "sub/.keep": ""},
         cmd=["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=100N*s/m..500N*s/m:2", "-o", "sub/../m.stow"], protect=["m.stow"]))
add(dict(id="c5.sweep_out_is_a_link_to_the_model", cat="5", expect="refused", files={"m.stow": DROP, "l.csv": Symlink("m.stow")},
         cmd=["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=100N*s/m..500N*s/m:2", "-o", "l.csv"], protect=["m.stow"]))
add(dict(id="c5.sweep_out_is_the_motion_table", cat="5", expect="refused",
         files={"tri.csv": triangle_csv(), "m.stow": tri_fatigue_model()},
         cmd=["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=100N*s/m..500N*s/m:2", "-o", "tri.csv"], protect=["tri.csv"],
         why="`-o` naming the scenario's motion table is refused"))
add(dict(id="c5.sweep_out_is_an_import", cat="5", expect="refused",
         files={"lib/bag.stow": "model b() {\n    particle p { mass = 1 kg }\n    contact floor: p on shelf { stiffness = 1 MN/m }\n}\n",
                "m.stow": "use lib.bag\nparam k = 1\nvehicle g { motion = stationary }\nmount x on g { at = (0, 0, 0) m }\ncargo c = b() in x\noutput f = c.floor.force * k\nsimulate { until = 0.1 s }\n"},
         cmd=["stow", "sweep", "m.stow", "-q", "--vary", "k=1..2:2", "-o", "lib/bag.stow"], protect=["lib/bag.stow"]))
add(dict(id="c5.merge_out_is_an_input", cat="5", expect="refused", files={"m.stow": DROP},
         pre=[["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=100N*s/m..500N*s/m:4", "--shard", f"{i}/2", "-o", f"p{i}.csv"] for i in (1, 2)],
         cmd=["stow", "merge", "p1.csv", "p2.csv", "-o", "p1.csv"], protect=["p1.csv"],
         why="merging into one of the shards would lose that shard: refused"))
add(dict(id="c5.run_out_holds_the_motion_table", cat="5", expect="refused",
         files={"d/timeseries.csv": constant_csv(), "d/m.stow": table_model('table("timeseries.csv")', start="drop(1 m)")},
         cmd=["stow", "run", "d/m.stow", "-q", "--out", "d"], protect=["d/timeseries.csv"],
         why="--out would overwrite the scenario's own motion table: refused"))
add(dict(id="c5.report_out_is_the_model", cat="5", expect="refused", files={"m.html": DROP},
         cmd=["stow", "report", "m.html", "-q", "-o", "m.html"], protect=["m.html"]))
add(dict(id="c5.plot_out_is_the_model", cat="5", expect="refused", files={"m.svg": DROP},
         cmd=["stow", "plot", "run", "m.svg", "-q", "-o", "m.svg"], protect=["m.svg"]))
add(dict(id="c5.plot_rainflow_out_is_the_input", cat="5", expect="refused", files={"s.svg": "t,x\n0,1\n1,5\n2,0\n3,4\n"},
         cmd=["stow", "plot", "rainflow", "s.svg", "--column", "x", "-q", "-o", "s.svg"], protect=["s.svg"]))
# `course` reads no model: no documented rule refuses `-o m.stow` for a model file it does not
# use; it writes its course there (whole, a CSV with the canonical header).
add(dict(id="c5.course_out_is_a_scenario", cat="5", expect="runs", files={"m.stow": DROP},
         cmd=["stow", "course", "--class", "E", "--speed", "21mph", "--length", "20m", "-q", "-o", "m.stow"],
         checks=[pred(lambda r: r.text("m.stow").startswith("t,fx,fy,fz,wx,wy,wz") and len(r.text("m.stow").splitlines()) > 2
                      or f"m.stow holds {r.text('m.stow')[:80]!r}", "m.stow is the course CSV", only_on_success=True)]))

# --- Output paths that are devices, FIFOs, folders, symlinks. -----------------------------------
OUTS = {
    "sweep": (["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=100N*s/m..500N*s/m:2", "-o"], "s.csv"),
    "course": (["stow", "course", "--class", "E", "--speed", "21mph", "--length", "20m", "-q", "-o"], "c.csv"),
    "report": (["stow", "report", "m.stow", "-q", "-o"], "r.html"),
    "plot_run": (["stow", "plot", "run", "m.stow", "-q", "-o"], "p.svg"),
    "plot_material": (["stow", "plot", "material", "steel_uml(uts = 300 MPa)", "-q", "-o"], "p.svg"),
    "merge": (["stow", "merge", "a.csv", "-q", "-o"], "m.csv"),
}
MERGE_IN = "variant,bag.c [N*s/m],error\n0,100,\n"
for cmdname, (argv, out) in OUTS.items():
    base = {"m.stow": DROP, "a.csv": MERGE_IN}
    add(dict(id=f"c5.out_fifo.{cmdname}", cat="5", expect="refused", files={**base, out: Fifo()}, timeout=15,
             cmd=argv + [out], protect=[out],
             why="an output that is a FIFO is written into (a reader may wait) or refused; never replaced by a regular file"))
    add(dict(id=f"c5.out_folder.{cmdname}", cat="5", expect="refused", files={**base, out: Dir()},
             cmd=argv + [out], protect=[out], status=2))
    add(dict(id=f"c5.out_symlink_kept.{cmdname}", cat="5", expect="clean", files={**base, "real/target": "old\n", out: Symlink("real/target")},
             cmd=argv + [out],
             checks=[pred(lambda r, out=out: (r.file(out).is_symlink() and r.text("real/target") != "old\n")
                          or (r.rc != 0 and r.file(out).is_symlink())
                          or f"`{out}` (a symlink to real/target) was replaced by a regular file; real/target still holds the old bytes",
                          "writing through a symlink updates its target", kind="file-loss")],
             why="`-o LINK` updates the file the link names (as `>` does), keeping the link"))
    add(dict(id=f"c5.out_parent_is_a_file.{cmdname}", cat="5", expect="refused", files={**base, "f": "x\n"},
             cmd=argv + ["f/" + out], protect=["f"], status=2))
    add(dict(id=f"c5.out_dev_null_link.{cmdname}", cat="5", expect="clean", files={**base, out: Symlink("/dev/null")},
             cmd=argv + [out],
             checks=[pred(lambda r, out=out: r.file(out).is_symlink() or
                          f"`{out}` -> /dev/null was replaced by a regular file: `-o /dev/null` itself would replace the device (as root)",
                          "a link to /dev/null stays", kind="file-loss")]))
# Missing output folder discovered only after the work.
for name, argv in [("sweep", ["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=100N*s/m..500N*s/m:2", "-o", "nodir/s.csv"]),
                   ("report", ["stow", "report", "m.stow", "-q", "-o", "nodir/r.html"]),
                   ("plot_run", ["stow", "plot", "run", "m.stow", "-q", "-o", "nodir/p.svg"]),
                   ("fatigue_plot", ["stow", "plot", "fatigue", "m.stow", "-q", "-o", "nodir/p.svg"])]:
    files = {"m.stow": SLOW}
    if name == "fatigue_plot":
        files = {"tri.csv": triangle_csv(n=2001), "m.stow": tri_fatigue_model().replace("until = end", "until = 12 s; max_step = 10 us")}
    add(dict(id=f"c5.missing_out_folder.{name}", cat="5", expect="refused", files=files, timeout=40, cmd=argv, status=2,
             checks=[elapsed_below(0.8, "the missing folder `nodir` is found before the work, not after it")],
             why="an output folder that does not exist is reported before the run, not after it"))
add(dict(id="c5.missing_out_folder.course", cat="5", expect="refused", files={}, timeout=40, status=2,
         cmd=["stow", "course", "--class", "E", "--speed", "21mph", "--length", "3km", "-q", "-o", "nodir/c.csv"],
         checks=[elapsed_below(0.5, "the missing folder is found before generating the course")]))
add(dict(id="c5.missing_out_folder.merge", cat="5", expect="refused", files={"a.csv": MERGE_IN},
         cmd=["stow", "merge", "a.csv", "-o", "nodir/m.csv"], status=2))

# --- merge of shards that are not one study. ----------------------------------------------------
def shards(model, spec, n, extra=(), names="p", sample=False):
    out = []
    for i in range(1, n + 1):
        axis = ["--sample", spec] if sample else ["--vary", spec]
        out.append(["stow", "sweep", model, "-q", *axis, *extra, "--shard", f"{i}/{n}", "-o", f"{names}{i}.csv"])
    return out


GRID = "bag.c=100N*s/m..500N*s/m:4"
MC = "bag.c=uniform(100N*s/m, 500N*s/m)"
add(dict(id="c5.merge.missing_last_shard", cat="5", expect="refused", files={"m.stow": DROP}, pre=shards("m.stow", GRID, 4),
         cmd=["stow", "merge", "p1.csv", "p2.csv", "p3.csv", "-o", "m.csv"], absent=["m.csv"],
         why="the study had 4 variants; variant 3 (shard 4/4) is missing: an error, nothing written"))
add(dict(id="c5.merge.missing_last_shard_mc", cat="5", expect="refused", files={"m.stow": DROP},
         pre=shards("m.stow", MC, 3, extra=["--samples", "9"], sample=True),
         cmd=["stow", "merge", "p1.csv", "p2.csv", "-o", "m.csv"], absent=["m.csv"]))
add(dict(id="c5.merge.missing_middle_shard", cat="5", expect="refused", files={"m.stow": DROP}, pre=shards("m.stow", GRID, 3),
         cmd=["stow", "merge", "p1.csv", "p3.csv", "-o", "m.csv"], absent=["m.csv"]))
add(dict(id="c5.merge.missing_shard_lists_all", cat="5", expect="refused", files={"m.stow": DROP},
         pre=shards("m.stow", "bag.c=100N*s/m..500N*s/m:7", 3),
         cmd=["stow", "merge", "p2.csv", "p3.csv", "-o", "m.csv"], absent=["m.csv"],
         checks=[stderr_has(r"0, 3,? (and )?6|0, 3, 6", "names every missing variant, 6 included")]))
add(dict(id="c5.merge.only_one_shard", cat="5", expect="refused", files={"m.stow": DROP}, pre=shards("m.stow", GRID, 2),
         cmd=["stow", "merge", "p1.csv", "-o", "m.csv"], absent=["m.csv"]))
add(dict(id="c5.merge.different_seeds", cat="5", expect="refused", files={"m.stow": DROP},
         pre=[["stow", "sweep", "m.stow", "-q", "--sample", MC, "--samples", "4", "--seed", "1", "--shard", "1/2", "-o", "p1.csv"],
              ["stow", "sweep", "m.stow", "-q", "--sample", MC, "--samples", "4", "--seed", "2", "--shard", "2/2", "-o", "p2.csv"]],
         cmd=["stow", "merge", "p1.csv", "p2.csv", "-o", "m.csv"], absent=["m.csv"],
         why="shards of Monte Carlo studies with different seeds are different studies"))
add(dict(id="c5.merge.different_sample_counts", cat="5", expect="refused", files={"m.stow": DROP},
         pre=[["stow", "sweep", "m.stow", "-q", "--sample", MC, "--samples", "4", "--shard", "1/2", "-o", "p1.csv"],
              ["stow", "sweep", "m.stow", "-q", "--sample", MC, "--samples", "5", "--shard", "2/2", "-o", "p2.csv"]],
         cmd=["stow", "merge", "p1.csv", "p2.csv", "-o", "m.csv"], absent=["m.csv"]))
add(dict(id="c5.merge.different_distributions", cat="5", expect="refused", files={"m.stow": DROP},
         pre=[["stow", "sweep", "m.stow", "-q", "--sample", MC, "--samples", "4", "--shard", "1/2", "-o", "p1.csv"],
              ["stow", "sweep", "m.stow", "-q", "--sample", "bag.c=normal(300N*s/m, 5N*s/m)", "--samples", "4", "--shard", "2/2", "-o", "p2.csv"]],
         cmd=["stow", "merge", "p1.csv", "p2.csv", "-o", "m.csv"], absent=["m.csv"]))
add(dict(id="c5.merge.different_grids", cat="5", expect="refused", files={"m.stow": DROP},
         pre=[["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=100N*s/m..500N*s/m:4", "--shard", "1/2", "-o", "p1.csv"],
              ["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=100N*s/m..900N*s/m:4", "--shard", "2/2", "-o", "p2.csv"]],
         cmd=["stow", "merge", "p1.csv", "p2.csv", "-o", "m.csv"], absent=["m.csv"]))
add(dict(id="c5.merge.different_models", cat="5", expect="refused",
         files={"m.stow": DROP, "n.stow": drop_model(h="80 mm", sim="until = 1 s")},
         pre=[["stow", "sweep", "m.stow", "-q", "--vary", GRID, "--shard", "1/2", "-o", "p1.csv"],
              ["stow", "sweep", "n.stow", "-q", "--vary", GRID, "--shard", "2/2", "-o", "p2.csv"]],
         cmd=["stow", "merge", "p1.csv", "p2.csv", "-o", "m.csv"], absent=["m.csv"]))
add(dict(id="c5.merge.different_overrides", cat="5", expect="refused", files={"m.stow": DROP},
         pre=[["stow", "sweep", "m.stow", "-q", "--vary", GRID, "--shard", "1/2", "-o", "p1.csv"],
              ["stow", "sweep", "m.stow", "-q", "--vary", GRID, "--set", "height=80mm", "--shard", "2/2", "-o", "p2.csv"]],
         cmd=["stow", "merge", "p1.csv", "p2.csv", "-o", "m.csv"], absent=["m.csv"]))
add(dict(id="c5.merge.different_split_counts", cat="5", expect="refused", files={"m.stow": DROP},
         pre=[["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=100N*s/m..500N*s/m:6", "--shard", "1/2", "-o", "p1.csv"],
              ["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=100N*s/m..500N*s/m:6", "--shard", "2/3", "-o", "p2.csv"]],
         cmd=["stow", "merge", "p1.csv", "p2.csv", "-o", "m.csv"], absent=["m.csv"]))
add(dict(id="c5.merge.same_shard_twice", cat="5", expect="refused", files={"m.stow": DROP}, pre=shards("m.stow", GRID, 2),
         cmd=["stow", "merge", "p1.csv", "p2.csv", "p2.csv", "-o", "m.csv"], absent=["m.csv"]))
add(dict(id="c5.merge.header_mismatch", cat="5", expect="refused", files={"m.stow": DROP},
         pre=[["stow", "sweep", "m.stow", "-q", "--vary", GRID, "--shard", "1/2", "-o", "p1.csv"],
              ["stow", "sweep", "m.stow", "-q", "--vary", "bag.k=50kN/m..80kN/m:4", "--shard", "2/2", "-o", "p2.csv"]],
         cmd=["stow", "merge", "p1.csv", "p2.csv", "-o", "m.csv"], absent=["m.csv"]))
H = "variant,bag.c [N*s/m],contact.max [N],contact.rms [N],bag.floor.touchdown,bag.floor.lift_off,error\n"
for name, body in [("non_numeric_cells", "0,abc,xyz,1229.09,5,4,\n1,200,3858.76,1166.66,4,3,\n"),
                   ("empty_measure_without_error", "0,100,,1229.09,5,4,\n1,200,3858.76,1166.66,4,3,\n"),
                   ("ragged_row", "0,100,4078.17\n1,200,3858.76,1166.66,4,3,\n"),
                   ("extra_cells", "0,100,4078.17,1229.09,5,4,,extra\n1,200,3858.76,1166.66,4,3,\n"),
                   ("nan_parameter", "0,NaN,4078.17,1229.09,5,4,\n1,200,3858.76,1166.66,4,3,\n"),
                   ("fractional_event_count", "0,100,4078.17,1229.09,5.5,4,\n1,200,3858.76,1166.66,4,3,\n"),
                   ("negative_event_count", "0,100,4078.17,1229.09,-5,4,\n1,200,3858.76,1166.66,4,3,\n"),
                   ("duplicate_header_line", H + "0,100,4078.17,1229.09,5,4,\n1,200,3858.76,1166.66,4,3,\n"),
                   ("error_and_measures", "0,100,4078.17,1229.09,5,4,boom\n1,200,3858.76,1166.66,4,3,\n")]:
    add(dict(id=f"c5.merge.{name}", cat="5", expect="refused", files={"a.csv": H + body},
             cmd=["stow", "merge", "a.csv", "-o", "m.csv"], absent=["m.csv"],
             why="a shard that no sweep can have written (a corrupted cell) is an error naming the file and line"))
add(dict(id="c5.merge.header_only", cat="5", expect="clean", files={"a.csv": H}, cmd=["stow", "merge", "a.csv", "-o", "m.csv"]))
for name, text in [("empty_file", ""), ("no_variant_column", "x,y\n1,2\n"),
                   ("binary", "\x00\x01\x02\xff")]:
    add(dict(id=f"c5.merge.{name}", cat="5", expect="refused", files={"a.csv": text},
             cmd=["stow", "merge", "a.csv", "-o", "m.csv"], absent=["m.csv"]))
add(dict(id="c5.merge.crlf_shard", cat="5", expect="clean", files={"m.stow": DROP}, pre=shards("m.stow", GRID, 2) + [
    ["python3", "-c", "d=open('p2.csv').read();open('p2.csv','w',newline='').write(d.replace('\\n','\\r\\n'))"]],
    cmd=["stow", "merge", "p1.csv", "p2.csv", "-o", "m.csv"],
    checks=[pred(lambda r: r.rc != 0 or "\r" not in r.text("m.csv") or "mixed line endings in the merged file", "one line ending")]))
add(dict(id="c5.merge.keeps_old_on_error", cat="5", expect="no-loss", files={"m.stow": DROP, "m.csv": "old\n"},
         pre=shards("m.stow", GRID, 3), cmd=["stow", "merge", "p1.csv", "p3.csv", "-o", "m.csv"], protect=["m.csv"]))
add(dict(id="c5.merge.missing_input_file", cat="5", expect="refused", files={"a.csv": MERGE_IN},
         cmd=["stow", "merge", "a.csv", "nope.csv", "-o", "m.csv"], absent=["m.csv"], status=2))
# sweep keeps the old file when refused.
add(dict(id="c5.sweep_bad_option_keeps_old", cat="5", expect="no-loss", files={"m.stow": DROP, "s.csv": "old\n"},
         cmd=["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=1..2", "-o", "s.csv"], protect=["s.csv"]))
add(dict(id="c5.course_bad_option_keeps_old", cat="5", expect="no-loss", files={"c.csv": "old\n"},
         cmd=["stow", "course", "--class", "Z", "--speed", "21mph", "--length", "20m", "-o", "c.csv"], protect=["c.csv"]))
add(dict(id="c5.report_failed_run_keeps_old", cat="5", expect="no-loss", files={"m.stow": DROP, "r.html": "old\n"},
         cmd=["stow", "report", "m.stow", "-q", "--set", "bag.k=1e308N/m", "-o", "r.html"], protect=["r.html"]))
add(dict(id="c5.plot_failed_keeps_old", cat="5", expect="no-loss", files={"m.stow": DROP, "p.svg": "old\n"},
         cmd=["stow", "plot", "run", "m.stow", "-q", "--outputs", "nope", "-o", "p.svg"], protect=["p.svg"]))
