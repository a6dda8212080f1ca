"""Category 7: warnings. W0504 spikes in recorded logs (once per file, in the right place,
tunable, `-q`), W0603 unused parameters, W0407 unsupported particles, W0501 missing data."""

import math
import random

from lib import *  # noqa: F403

CASES = []
add = CASES.append

SNOW = Copy(str(BOREAL / "snow_imu_00.csv"))
LOAM = Copy(str(BOREAL / "sandy_loam_imu_10.csv"))
ASPH = Copy(str(BOREAL / "asphalt_imu_02.csv"))


def imu_scn(name="s.csv", extra="", vehicles=1):
    vs = "\n".join(f'vehicle v{i} {{ motion = table("{name}", format = imu{extra}) }}' for i in range(vehicles))
    ms = "\n".join(f"mount m{i} on v{i} {{ at = (-0.3, 0, 0.2) m }}" for i in range(vehicles))
    cs = "\n".join(f"cargo b{i} = sand_bag() in m{i}" for i in range(vehicles))
    return f"""use cargo.sand_bag
{vs}
{ms}
{cs}
output f = b0.force
simulate {{ until = end }}
"""


W = r"^warning\[W0504\]"
add(dict(id="c7.spikes.snow_run", cat="7", expect="runs", files={"s.csv": SNOW, "m.stow": imu_scn()},
         cmd=["stow", "run", "m.stow"], checks=[count_stderr(W, 1, 3, "the snow log's spikes, each once")]))
add(dict(id="c7.spikes.same_file_two_vehicles", cat="7", expect="runs", files={"s.csv": SNOW, "m.stow": imu_scn(vehicles=2)},
         cmd=["stow", "run", "m.stow"], checks=[count_stderr(W, 1, 3, "one file read by two vehicles: its spikes are reported once")],
         why="spike warnings are printed once per file, however many vehicles read it"))
add(dict(id="c7.spikes.same_file_three_vehicles_repeat", cat="7", expect="runs",
         files={"s.csv": SNOW, "m.stow": imu_scn(vehicles=3, extra=", repeat = 2")},
         cmd=["stow", "run", "m.stow"], checks=[count_stderr(W, 1, 3, "once per file")]))
add(dict(id="c7.spikes.repeat", cat="7", expect="runs", files={"s.csv": SNOW, "m.stow": imu_scn(extra=", repeat = 3")},
         cmd=["stow", "run", "m.stow"], checks=[count_stderr(W, 1, 3, "a repeated table's spikes once")]))
add(dict(id="c7.spikes.sweep_once", cat="7", expect="runs", files={"s.csv": SNOW, "m.stow": imu_scn()},
         cmd=["stow", "sweep", "m.stow", "--vary", "b0.c=100N*s/m..500N*s/m:4", "-o", "x.csv"],
         checks=[count_stderr(W, 1, 3, "a sweep reports the table's spikes once, not once per variant")]))
add(dict(id="c7.spikes.fit_once", cat="7", expect="clean", timeout=60, files={"s.csv": SNOW, "m.stow": imu_scn()},
         pre=[["stow", "run", "m.stow", "-q", "--out", "ref"]],
         cmd=["stow", "fit", "m.stow", "--reference", "ref/timeseries.csv", "--column", "f", "--vary", "b0.c", "--max-evaluations", "10"],
         checks=[count_stderr(W, 0, 3, "a fit reports the spikes once")]))
add(dict(id="c7.spikes.quiet", cat="7", expect="runs", files={"s.csv": SNOW, "m.stow": imu_scn()},
         cmd=["stow", "run", "m.stow", "-q"], checks=[count_stderr(W, 0, 1, "-q silences the spike warnings (or sums them up in one line)")],
         why="`-q` in a script: no warning noise (or one summary line)"))
add(dict(id="c7.spikes.quiet_sweep", cat="7", expect="runs", files={"s.csv": LOAM, "m.stow": imu_scn()},
         cmd=["stow", "sweep", "m.stow", "-q", "--vary", "b0.c=100N*s/m..500N*s/m:2", "-o", "x.csv"],
         checks=[count_stderr(W, 0, 1, "-q silences the spike warnings")]))
add(dict(id="c7.spikes.loam_count", cat="7", expect="runs", files={"s.csv": LOAM, "m.stow": imu_scn()},
         cmd=["stow", "run", "m.stow"], checks=[count_stderr(W, 1, 10, "a handful of spike warnings for the loam log")]))
add(dict(id="c7.spikes.asphalt_none", cat="7", expect="runs", files={"s.csv": ASPH, "m.stow": imu_scn()},
         cmd=["stow", "run", "m.stow"], checks=[count_stderr(W, 0, 0, "no spike in the asphalt log")]))
for opt in ["spike_threshold = 30"]:
    add(dict(id=f"c7.spikes.tunable.{opt.split()[0]}", cat="7", expect="runs", files={"s.csv": SNOW, "m.stow": imu_scn(extra=", " + opt)},
             cmd=["stow", "run", "m.stow"], checks=[count_stderr(W, 0, 1, "a raised threshold silences the weaker spikes")],
             why="the spike threshold (8 robust SD by default, language.md W0504) can be set per table"))
add(dict(id="c7.spikes.json_stdout_clean", cat="7", expect="runs", files={"s.csv": SNOW, "m.stow": imu_scn()},
         cmd=["stow", "run", "m.stow", "--json"], checks=[pred(lambda r: bool(r.json), "stdout is JSON with warnings on stderr")]))
add(dict(id="c7.spikes.check_is_silent", cat="7", expect="runs", files={"s.csv": SNOW, "m.stow": imu_scn()},
         cmd=["stow", "check", "m.stow"], checks=[count_stderr(W, 0, 3, "")]))
# A synthetic log with one spike at a known line.
rnd = random.Random(3)
for k, col in [(300, "fz"), (10, "fx"), (998, "wz")]:
    rows = []
    for i in range(1000):
        r = [i / 100, rnd.gauss(0, 0.05), rnd.gauss(0, 0.05), 9.81 + rnd.gauss(0, 0.05), rnd.gauss(0, 0.01), rnd.gauss(0, 0.01), rnd.gauss(0, 0.01)]
        if i == k:
            r[["t", "fx", "fy", "fz", "wx", "wy", "wz"].index(col)] += 50
        rows.append(r)
    csvtext = canonical_csv(rows)
    add(dict(id=f"c7.spike_location.{col}_row{k}", cat="7", expect="runs",
             files={"t.csv": csvtext, "m.stow": table_model('table("t.csv")', start="drop(1 mm)")},
             cmd=["stow", "run", "m.stow"],
             checks=[count_stderr(W, 1, 1, "exactly the one spike"),
                     stderr_has(rf"line {k + 2}, column \d+ \(`{col}`\)", f"the spike at line {k + 2}, column `{col}`")]))
    add(dict(id=f"c7.spike_outside_window.{col}_row{k}", cat="7", expect="runs",
             files={"t.csv": csvtext, "m.stow": table_model('table("t.csv", from = 0.05 s, to = 0.08 s)' if k > 100 else
                                                           'table("t.csv", from = 5 s, to = 8 s)', start="drop(1 mm)")},
             cmd=["stow", "run", "m.stow"], checks=[count_stderr(W, 0, 0, "no warning for a spike outside the window")]))
# W0603, W0407, W0501, W0220.
add(dict(id="c7.w0603.unused_param", cat="7", expect="runs",
         files={"m.stow": drop_model().replace("param height", "param unused = 3 kg\nparam height")},
         cmd=["stow", "check", "m.stow"], checks=[count_stderr(r"W0603", 1, 1, "")]))
add(dict(id="c7.w0407.loose_particle", cat="7", expect="runs", files={"m.stow": "model m() { particle p { mass = 1 kg } }\n"},
         cmd=["stow", "check", "m.stow"], checks=[count_stderr(r"W0407", 1, 1, "")]))
add(dict(id="c7.w0407.loose_particle_run_drop", cat="7", expect="clean",
         files={"m.stow": "model m() { particle p { mass = 1 kg } }\nvehicle g { motion = stationary }\nmount b on g { at = (0, 0, 0) m }\ncargo c = m() in b { start = drop(1 m) }\noutput q = c.p.q\nsimulate { until = 1 s }\n"},
         cmd=["stow", "run", "m.stow", "--json"],
         checks=[count_stderr(r"W0407|rests on nothing", 1, 5, "the run also warns that the particle falls for ever"),
                 json_close("outputs.q.min", 1 - 0.5 * 9.80665, rel=1e-9)]))
add(dict(id="c7.w0501.missing_table", cat="7", expect="runs", files={"m.stow": table_model('table("nope.csv")')},
         cmd=["stow", "check", "m.stow"], checks=[count_stderr(r"W0501", 1, 1, "")]))
add(dict(id="c7.w0220.unit_name_value", cat="7", expect="runs", files={"m.stow": drop_model().replace("param height", "param g = 9.81 m/s^2\nparam w = 10 N / g\nparam height")},
         cmd=["stow", "check", "m.stow"], checks=[count_stderr(r"W0220", 1, 1, "")]))
add(dict(id="c7.warnings_short_format", cat="7", expect="runs", files={"m.stow": drop_model().replace("param height", "param unused = 3 kg\nparam height").replace("model", "model") + "model loose() { particle p { mass = 1 kg } }\n"},
         cmd=["stow", "check", "m.stow", "--short"], checks=[count_stderr(r"^m\.stow:\d+:\d+: warning\[W0", 2, 2, "file:line:col per warning")]))
add(dict(id="c7.warnings_json_counts", cat="7", expect="runs", files={"m.stow": drop_model().replace("param height", "param unused = 3 kg\nparam height").replace("model", "model") + "model loose() { particle p { mass = 1 kg } }\n"},
         cmd=["stow", "check", "m.stow", "--json"], checks=[json_pred("files[0].warnings", lambda n: n == 2, "2 warnings")]))
add(dict(id="c7.warning_quiet_check", cat="7", expect="runs", files={"m.stow": drop_model().replace("param height", "param unused = 3 kg\nparam height").replace("model", "model") + "model loose() { particle p { mass = 1 kg } }\n"},
         cmd=["stow", "check", "m.stow", "-q"], checks=[count_stderr(r"warning\[", 0, 2, "")]))
# W0603 for a sweep axis that changes nothing.
add(dict(id="c7.sweep_unused_axis_warns", cat="7", expect="clean",
         files={"m.stow": drop_model().replace("param height", "param unused = 3 kg\nparam height")},
         cmd=["stow", "sweep", "m.stow", "--vary", "unused=1kg..2kg:2", "-o", "s.csv"],
         checks=[refused_or_warned("a sweep axis nothing uses", r"(unused|never used|changes nothing)")]))
