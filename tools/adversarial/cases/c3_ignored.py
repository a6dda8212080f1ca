"""Category 3: inputs that are accepted and silently ignored (or misread): table options on
a canonical table, unknown keys, a reference's time unit, options that change nothing."""

from lib import *  # noqa: F403

CASES = []
add = CASES.append

G_TABLE = constant_csv(fz=1.2)            # a canonical table written in g
W_TABLE = constant_csv(w=(2, 0, 0))       # rotating about x at 2 rad/s

# --- A canonical table with `units`: in g, the g-load is 1.2, not 0.122. -----------------------
for units in ["{ fz = gn }", "{ fz = 1 gn }", "{ fx = gn, fy = gn, fz = gn }"]:
    add(dict(id=f"c3.canonical_units.{units.replace(' ', '')}", cat="3", expect="clean",
             files={"g.csv": G_TABLE, "m.stow": table_model(f'table("g.csv", units = {units})', start="drop(1 m)")},
             cmd=["stow", "run", "m.stow", "--json"],
             checks=[json_close("outputs.gload.mean", 1.2, rel=1e-6)],
             why="`units` on a canonical table converts the columns (g-load 1.2), or is refused; never ignored"))
add(dict(id="c3.canonical_units.deg_per_s", cat="3", expect="clean",
         files={"w.csv": constant_csv(w=(0, 0, 114.59155902616465)),
                "m.stow": table_model('table("w.csv", units = { wz = 1 deg/s })', at="(1, 0, 0) m", normal="(-1, 0, 0)", start="drop(1 m)")},
         cmd=["stow", "run", "m.stow", "--json"],
         checks=[json_close("outputs.gload.mean", 4 / 9.80665, rel=1e-6)],
         why="114.59 deg/s is 2 rad/s: centripetal 4 m/s^2 at 1 m"))
add(dict(id="c3.canonical_units.unknown_key", cat="3", expect="refused",
         files={"g.csv": G_TABLE, "m.stow": table_model('table("g.csv", units = { bogus = gn })', start="drop(1 m)")},
         cmd=["stow", "run", "m.stow"], why="a unit for a column that does not exist is an error"))
add(dict(id="c3.imu_units.unknown_key", cat="3", expect="refused",
         files={"i.csv": "time,wx,wy,wz,ax,ay,az\n" + "".join(f"{i / 10},0,0,0,0,0,9.80665\n" for i in range(11)),
                "m.stow": table_model('table("i.csv", format = imu, units = { azz = gn })', start="drop(1 m)")},
         cmd=["stow", "run", "m.stow"], why="a typo in a units key (azz) is an error, not ignored"))
add(dict(id="c3.imu_units.wrong_dimension", cat="3", expect="refused",
         files={"i.csv": "time,wx,wy,wz,ax,ay,az\n" + "".join(f"{i / 10},0,0,0,0,0,1\n" for i in range(11)),
                "m.stow": table_model('table("i.csv", format = imu, units = { az = 1 kg })', start="drop(1 m)")},
         cmd=["stow", "run", "m.stow"], why="an accelerometer in kg is a dimension error"))
add(dict(id="c3.imu_units.gyro_in_gn", cat="3", expect="refused",
         files={"i.csv": "time,wx,wy,wz,ax,ay,az\n" + "".join(f"{i / 10},1,0,0,0,0,9.80665\n" for i in range(11)),
                "m.stow": table_model('table("i.csv", format = imu, units = { wx = gn })', start="drop(1 m)")},
         cmd=["stow", "run", "m.stow"], why="a gyro in units of g is a dimension error"))
# --- `columns` on a canonical table. -----------------------------------------------------------
REN = "time,a,b,c,d,e,f\n" + "".join(f"{i / 10},0,0,9.80665,0,0,0\n" for i in range(11))
add(dict(id="c3.canonical_columns.rename_all", cat="3", expect="runs",
         files={"r.csv": REN, "m.stow": table_model('table("r.csv", columns = { t = "time", fx = "a", fy = "b", fz = "c", wx = "d", wy = "e", wz = "f" })', start="drop(1 m)")},
         cmd=["stow", "run", "m.stow", "--json"], checks=[json_close("outputs.gload.mean", 1.0, rel=1e-9)],
         why="`columns` renames the canonical channels as documented"))
add(dict(id="c3.canonical_columns.swap_fz", cat="3", expect="clean",
         files={"s.csv": "t,fx,fy,fz,wx,wy,wz,vert\n" + "".join(f"{i / 10},0,0,0,0,0,0,9.80665\n" for i in range(11)),
                "m.stow": table_model('table("s.csv", columns = { fz = "vert" })', start="drop(1 m)")},
         cmd=["stow", "run", "m.stow", "--json"], checks=[json_close("outputs.gload.mean", 1.0, rel=1e-9)],
         why="fz read from the column `vert` (g-load 1), or refused; never the old fz column"))
add(dict(id="c3.canonical_columns.unknown_key", cat="3", expect="refused",
         files={"w.csv": constant_csv(), "m.stow": table_model('table("w.csv", columns = { fzz = "fz" })', start="drop(1 m)")},
         cmd=["stow", "run", "m.stow"], why="a rename of a channel that does not exist is an error"))
add(dict(id="c3.imu_columns.unknown_key", cat="3", expect="refused",
         files={"i.csv": "time,wx,wy,wz,ax,ay,az\n" + "".join(f"{i / 10},0,0,0,0,0,9.80665\n" for i in range(11)),
                "m.stow": table_model('table("i.csv", format = imu, columns = { gyro_x = "wx" })', start="drop(1 m)")},
         cmd=["stow", "run", "m.stow"], why="columns keys are channel names (wx), not file columns"))
add(dict(id="c3.imu_columns.missing_target", cat="3", expect="refused",
         files={"i.csv": "time,wx,wy,wz,ax,ay,az\n" + "".join(f"{i / 10},0,0,0,0,0,9.80665\n" for i in range(11)),
                "m.stow": table_model('table("i.csv", format = imu, columns = { ax = "nope" })', start="drop(1 m)")},
         cmd=["stow", "run", "m.stow"]))
# --- `offset` on a canonical table. ------------------------------------------------------------
add(dict(id="c3.canonical_offset", cat="3", expect="clean",
         files={"w.csv": W_TABLE, "m.stow": table_model('table("w.csv", offset = (0, 0, 1) m)', start="drop(1 m)")},
         cmd=["stow", "run", "m.stow", "--json"],
         checks=[pred(lambda r: abs(r.json["outputs"]["gload"]["mean"] - 1) > 0.3 or
                      "the offset changed nothing (g-load 1.0; with the offset applied it is 1 - 4/9.81 = 0.59, as for format = imu)",
                      "offset applied")],
         why="`offset` is applied (as for an IMU log) or refused for a canonical table"))
add(dict(id="c3.kinematics_offset", cat="3", expect="clean",
         files={"k.csv": "time,ax,ay,az,roll,pitch,yaw,wx,wy,wz\n" + "".join(f"{i / 10},0,0,0,0,0,0,2,0,0\n" for i in range(11)),
                "m.stow": table_model('table("k.csv", format = kinematics, offset = (0, 0, 1) m)', start="drop(1 m)")},
         cmd=["stow", "run", "m.stow", "--json"],
         checks=[pred(lambda r: abs(r.json["outputs"]["gload"]["mean"] - 1) > 0.3 or "offset changed nothing", "offset applied")]))

# --- fit reading the reference's time unit from its header. ------------------------------------
MK_REF = ["stow", "run", "m.stow", "-q", "--out", "ref"]


def ref_conv(scale, header, dest):
    return ["python3", "-c", "import csv;r=list(csv.reader(open('ref/timeseries.csv')));"
            f"open('{dest}','w').write('{header}\\n'+''.join(f'{{float(a)*{scale}!r}},{{b}}\\n' for a,b in r[1:]))"]


for name, scale, header in [("ms", 1000, "t [ms],contact [N]"), ("min", 1 / 60, "t [min],contact [N]"),
                            ("us", 1e6, "time [us],contact [N]")]:
    add(dict(id=f"c3.fit_reference_time_unit.{name}", cat="3", expect="clean", timeout=40,
             files={"m.stow": drop_model()}, pre=[MK_REF, ref_conv(scale, header, "r.csv")],
             cmd=["stow", "fit", "m.stow", "--reference", "r.csv", "--column", "contact", "--vary", "bag.c",
                  "--max-evaluations", "20", "--json"],
             checks=[json_pred("relative_rms", lambda x: x is not None and x < 1e-6,
                               "the reference's time unit in its header is converted (or refused): it is the model's own run")],
             why="a `t [ms]` header is converted like a value unit, or refused; not read as seconds"))
add(dict(id="c3.fit_reference_time_unit.bad_unit", cat="3", expect="refused", timeout=40,
         files={"m.stow": drop_model()}, pre=[MK_REF, ref_conv(1, "t [kg],contact [N]", "r.csv")],
         cmd=["stow", "fit", "m.stow", "--reference", "r.csv", "--column", "contact", "--vary", "bag.c", "--max-evaluations", "5"],
         why="a time column in kg is an error"))
add(dict(id="c3.fit_reference_value_unit_wrong_dim", cat="3", expect="refused", timeout=40,
         files={"m.stow": drop_model()},
         pre=[MK_REF, ["python3", "-c", "import csv;r=list(csv.reader(open('ref/timeseries.csv')));"
                       "open('r.csv','w').write('t [s],contact [m]\\n'+''.join(f'{a},{b}\\n' for a,b in r[1:]))"]],
         cmd=["stow", "fit", "m.stow", "--reference", "r.csv", "--column", "contact", "--vary", "bag.c", "--max-evaluations", "5"],
         why="a reference in metres against an output in newtons is an error"))
add(dict(id="c3.fit_reference_all_after_end", cat="3", expect="refused", timeout=40,
         files={"m.stow": drop_model()},
         pre=[MK_REF, ["python3", "-c", "import csv;r=list(csv.reader(open('ref/timeseries.csv')));"
                       "open('r.csv','w').write('t [s],contact [N]\\n'+''.join(f'{float(a)+100},{b}\\n' for a,b in r[1:]))"]],
         cmd=["stow", "fit", "m.stow", "--reference", "r.csv", "--column", "contact", "--vary", "bag.c", "--max-evaluations", "5"],
         why="a reference that lies entirely after the run's end leaves nothing to compare: an error"))
add(dict(id="c3.fit_reference_zero_signal", cat="3", expect="refused", timeout=40,
         files={"m.stow": drop_model(), "r.csv": "t [s],contact [N]\n" + "".join(f"{i / 100},0\n" for i in range(100))},
         cmd=["stow", "fit", "m.stow", "--reference", "r.csv", "--column", "contact", "--vary", "bag.c", "--max-evaluations", "5"],
         why="a reference that is zero throughout has no RMS to compare with (inf %): an error"))
add(dict(id="c3.fit_output_option", cat="3", expect="refused", timeout=40,
         files={"m.stow": drop_model()}, pre=[MK_REF],
         cmd=["stow", "fit", "m.stow", "--reference", "ref/timeseries.csv", "--column", "contact", "--output", "nonexistent",
              "--vary", "bag.c", "--max-evaluations", "5"]))
add(dict(id="c3.fit_vary_unused_parameter", cat="3", expect="clean", timeout=40,
         files={"m.stow": drop_model().replace("param height", "param unused = 3 kg\nparam height")}, pre=[MK_REF],
         cmd=["stow", "fit", "m.stow", "--reference", "ref/timeseries.csv", "--column", "contact", "--vary", "unused",
              "--max-evaluations", "20"],
         checks=[refused_or_warned("fitting a parameter nothing uses", r"(unused|never used|changes nothing|no effect)")]))

# --- Run-time options that change nothing. -----------------------------------------------------
add(dict(id="c3.until_beyond_table_end", cat="3", expect="clean",
         files={"w.csv": constant_csv(), "m.stow": table_model('table("w.csv")', sim="until = 5 s")},
         cmd=["stow", "run", "m.stow"],
         checks=[refused_or_warned("the motion table ends at 1 s but the run goes to 5 s", r"(end|beyond|after|extrapol|hold)")],
         why="running past the end of a motion table is refused or warned about (what motion is used after it?)"))
add(dict(id="c3.until_flag_beyond_table_end", cat="3", expect="clean",
         files={"w.csv": constant_csv(), "m.stow": table_model('table("w.csv")')},
         cmd=["stow", "run", "m.stow", "--until", "100s"],
         checks=[refused_or_warned("--until 100 s on a 1 s table", r"(end|beyond|after|extrapol|hold)")]))
add(dict(id="c3.set_unused_parameter_warns", cat="3", expect="runs",
         files={"m.stow": drop_model().replace("param height", "param unused = 3 kg\nparam height")},
         cmd=["stow", "run", "m.stow", "--set", "unused=5kg"],
         checks=[count_stderr(r"W0603|never used|changes nothing", 1, 10, "an override of an unused parameter is pointed out")]))
add(dict(id="c3.set_twice_same_name", cat="3", expect="clean", files={"m.stow": drop_model()},
         cmd=["stow", "run", "m.stow", "--json", "--set", "height=10mm", "--set", "height=80mm"],
         checks=[pred(lambda r: r.rc != 0 or abs(r.json["events"]["first_touchdown"] - t_touchdown(0.08)) < 1e-6
                      or re.search("warning", r.stderr, re.I) or "the second --set of `height` was silently ignored",
                      "the last override wins, or it is an error")]))
add(dict(id="c3.sweep_vary_and_set_same_name", cat="3", expect="clean", files={"m.stow": drop_model()},
         cmd=["stow", "sweep", "m.stow", "-q", "--set", "bag.c=1N*s/m", "--vary", "bag.c=100N*s/m..200N*s/m:2", "-o", "s.csv"],
         checks=[refused_or_warned("--set and --vary of the same parameter", r"(both|twice|override|set)")]))
add(dict(id="c3.sweep_vary_twice_same_name", cat="3", expect="refused", files={"m.stow": drop_model()},
         cmd=["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=100N*s/m..200N*s/m:2", "--vary", "bag.c=300N*s/m..400N*s/m:2", "-o", "s.csv"],
         why="one parameter on two axes is an error"))
add(dict(id="c3.sweep_vary_and_sample", cat="3", expect="refused", files={"m.stow": drop_model()},
         cmd=["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=100N*s/m..200N*s/m:2", "--sample", "bag.k=uniform(50kN/m, 60kN/m)",
              "--samples", "3", "-o", "s.csv"],
         why="a grid and a Monte Carlo sample together: refused or documented"))
add(dict(id="c3.sweep_samples_without_sample", cat="3", expect="refused", files={"m.stow": drop_model()},
         cmd=["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=100N*s/m..200N*s/m:2", "--samples", "50", "-o", "s.csv"],
         why="--samples without --sample is ignored silently otherwise"))
add(dict(id="c3.sweep_seed_on_grid", cat="3", expect="clean", files={"m.stow": drop_model()},
         cmd=["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=100N*s/m..200N*s/m:2", "--seed", "9", "-o", "s.csv"],
         checks=[refused_or_warned("--seed on a grid does nothing", r"(seed)")]))
add(dict(id="c3.sweep_nothing_to_vary", cat="3", expect="refused", files={"m.stow": drop_model()},
         cmd=["stow", "sweep", "m.stow", "-q", "-o", "s.csv"]))
add(dict(id="c3.sweep_vary_one_point_range", cat="3", expect="clean", files={"m.stow": drop_model()},
         cmd=["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=100N*s/m..500N*s/m:1", "-o", "s.csv"],
         checks=[refused_or_warned("a one-point axis from 100 to 500 uses only 100", r"(one|single|HI|ignored|1)")]))
add(dict(id="c3.plot_run_from_after_to", cat="3", expect="refused", files={"m.stow": drop_model()},
         cmd=["stow", "plot", "run", "m.stow", "--from", "1s", "--to", "0.5s", "-o", "p.svg"], absent=["p.svg"]))
add(dict(id="c3.plot_run_window_outside", cat="3", expect="refused", files={"m.stow": drop_model()},
         cmd=["stow", "plot", "run", "m.stow", "--from", "10s", "--to", "20s", "-o", "p.svg"], absent=["p.svg"],
         why="a window after the run's end draws nothing: an error"))
add(dict(id="c3.plot_run_unknown_output", cat="3", expect="refused", files={"m.stow": drop_model()},
         cmd=["stow", "plot", "run", "m.stow", "--outputs", "nope", "-o", "p.svg"], absent=["p.svg"]))
add(dict(id="c3.plot_run_outputs_empty_item", cat="3", expect="refused", files={"m.stow": drop_model()},
         cmd=["stow", "plot", "run", "m.stow", "--outputs", "contact,,", "-o", "p.svg"], absent=["p.svg"]))
for size in ["0x0", "10x10", "100000x100000", "-5x10", "axb", "1600x"]:
    add(dict(id=f"c3.plot_size.{size}", cat="3", expect="refused" if size not in ("10x10",) else "clean",
             files={"m.stow": drop_model()}, cmd=["stow", "plot", "run", "m.stow", "--size", size, "-o", "p.png"],
             absent=["p.png"] if size != "10x10" else []))
# Rainflow hysteresis: honoured by plot rainflow too.
STEPS = "t,x\n" + "".join(f"{i},{(i % 2) * 10 + (i % 7)}\n" for i in range(200))
add(dict(id="c3.plot_rainflow_hysteresis_honoured", cat="3", expect="refused",
         files={"s.csv": STEPS}, cmd=["stow", "plot", "rainflow", "s.csv", "--column", "x", "--hysteresis", "1000", "-o", "p.svg"],
         why="with every excursion below the hysteresis there is nothing to plot (as for a constant)"))
for h in ["0.5", "5", "16.9", "20", "1e6"]:
    ref_cycles = rainflow_astm([(i % 2) * 10 + (i % 7) for i in range(200)])
    add(dict(id=f"c3.rainflow_hysteresis.{h}", cat="3", expect="runs", files={"s.csv": STEPS},
             cmd=["stow", "rainflow", "s.csv", "--column", "x", "--json", "--hysteresis", h],
             checks=[pred(lambda r, h=float(h): all(c[0] >= h for c in r.json["cycles"]) or
                          f"cycles below the hysteresis {h}: {[c[0] for c in r.json['cycles'] if c[0] < h][:5]}",
                          "no counted range below the hysteresis")]))
add(dict(id="c3.rainflow_hysteresis_nan", cat="3", expect="refused", files={"s.csv": STEPS},
         cmd=["stow", "rainflow", "s.csv", "--column", "x", "--hysteresis", "nan"]))
add(dict(id="c3.rainflow_negative_zero_total", cat="3", expect="runs", files={"s.csv": STEPS},
         cmd=["stow", "rainflow", "s.csv", "--column", "x", "--json", "--hysteresis", "1000"],
         checks=[stdout_lacks(r"-0\.0", "prints a negative zero count")]))
add(dict(id="c3.rainflow_bins_zero", cat="3", expect="refused", files={"s.csv": STEPS},
         cmd=["stow", "rainflow", "s.csv", "--column", "x", "--bins", "0"], status=2,
         why="--bins 0 is refused (as plot rainflow refuses it), not a table with no rows"))
add(dict(id="c3.rainflow_four_point_residue_repeat", cat="3", expect="clean", files={"s.csv": STEPS},
         cmd=["stow", "rainflow", "s.csv", "--column", "x", "--json", "--method", "four-point", "--residue", "repeat"]))
# Table options.
for opt, exp in [("repeat = 0", "refused"), ("repeat = 2.5", "refused"), ("from = 0.8 s, to = 0.2 s", "refused"),
                 ("from = -1 s", "refused"), ("to = 50 s", "refused"), ("scale = nan", "refused"),
                 ("format = imu, columns = { wx = 1 }", "refused"), ("path = \"w.csv\"", "refused"), ("units = 3", "refused")]:
    add(dict(id=f"c3.table_option.{opt.replace(' ', '')[:40]}", cat="3", expect=exp,
             files={"w.csv": constant_csv(), "m.stow": table_model(f'table("w.csv", {opt})', start="drop(1 m)")},
             cmd=["stow", "run", "m.stow"]))
# The `course` sample option is honoured.
add(dict(id="c3.course_sample_honoured", cat="3", expect="runs",
         files={"m.stow": table_model("course(class = C, speed = 10 m/s, length = 20 m, sample = 250 Hz)", sim="until = end")},
         cmd=["stow", "run", "m.stow", "--json"], checks=[json_close("t_end", 2.0, rel=0.01)]))
# `--backend interp` and `--force` where nothing is run.
add(dict(id="c3.check_ignores_set", cat="3", expect="clean", files={"m.stow": drop_model()},
         cmd=["stow", "emit", "--ir", "m.stow", "--set", "height=1m"]))
add(dict(id="c3.emit_two_stages", cat="3", expect="refused", files={"m.stow": drop_model()},
         cmd=["stow", "emit", "--ast", "--ir", "m.stow"], why="two stages at once: one is silently dropped otherwise"))
add(dict(id="c3.emit_no_stage", cat="3", expect="refused", files={"m.stow": drop_model()},
         cmd=["stow", "emit", "m.stow"]))
# Fatigue options honoured.
tri = triangle_csv()
add(dict(id="c3.fatigue_miner_original", cat="3", expect="runs",
         files={"tri.csv": triangle_csv(amp=0.5), "m.stow": tri_fatigue_model(method="strain_life", material="material = steel_uml(uts = 300 MPa)",
                                                                          extra="miner = original")},
         cmd=["stow", "fatigue", "m.stow", "--json"], checks=[json_close("fatigue.f.cases.f.damage", 0.0, abs_=0)],
         why="cycles below the endurance do no damage with miner = original"))
add(dict(id="c3.fatigue_mean_correction_matters", cat="3", expect="runs",
         files={"tri.csv": tri, "m.stow": tri_fatigue_model(method="strain_life(mean = none)", material="material = steel_uml(uts = 300 MPa)",
                                                              stress="100 MPa * box.gload + 200 MPa")},
         pre=[["python3", "-c", "open('m2.stow','w').write(open('m.stow').read().replace('mean = none','mean = swt'))"]],
         cmd=["stow", "fatigue", "m.stow", "--json"], cmd2=["stow", "fatigue", "m2.stow", "--json"],
         checks=[pred(lambda r: r.json["fatigue"]["f"]["cases"]["f"]["damage"] != r.other.json["fatigue"]["f"]["cases"]["f"]["damage"],
                      "a 200 MPa mean stress changes the SWT damage against no correction")]))
