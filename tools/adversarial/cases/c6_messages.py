"""Category 6: errors that point at the user's mistake: the place, the cause, the wording, the
exit status; no raw control characters echoed; no follow-on errors."""

from lib import *  # noqa: F403

CASES = []
add = CASES.append

DROP = drop_model()


def scenario(cargo="sand_bag()", head="use cargo.sand_bag", extra="", motion="stationary"):
    return f"""{head}
vehicle hull {{ motion = {motion} }}
mount box on hull {{ at = (0, 0, 0) m }}
cargo bag = {cargo} in box
output f = bag.force
{extra}
simulate {{ until = 0.5 s }}
"""


# --- A wrong unit in a library call's argument: the error is at the user's argument. ----------
for arg, line_re in [("k = 75 kN", r"m\.stow:4"), ("c = 350 N", r"m\.stow:4"), ("total = 91 m", r"m\.stow:4"),
                     ("k_contact = 5 kg", r"m\.stow:4"), ("ratio = 0.4 kg", r"m\.stow:4"), ("shelf_mass = 1 N", r"m\.stow:4")]:
    for short in (False, True):
        add(dict(id=f"c6.library_argument_unit.{arg.split()[0]}{'.short' if short else ''}", cat="6", expect="refused",
                 files={"m.stow": scenario(cargo=f"sand_bag({arg})")},
                 cmd=["stow", "check", "m.stow"] + (["--short"] if short else []),
                 checks=[stderr_has(line_re, "points at the argument in m.stow line 4, where the mistake is")],
                 why=f"`sand_bag({arg})`: the error points at the argument in the user's file, not only inside the stdlib"))
add(dict(id="c6.library_argument_unit.particle_column", cat="6", expect="refused",
         files={"m.stow": scenario(cargo="particle_column(n = 5, k = 75 kN)", head="use cargo.particle_column")},
         cmd=["stow", "check", "m.stow"], checks=[stderr_has(r"m\.stow:4", "points at m.stow line 4")]))
add(dict(id="c6.library_argument_unit.run", cat="6", expect="refused",
         files={"m.stow": scenario(cargo="sand_bag(k = 75 kN)")}, cmd=["stow", "run", "m.stow"],
         checks=[stderr_has(r"m\.stow:4", "points at m.stow line 4")]))
add(dict(id="c6.library_argument_unit.json", cat="6", expect="refused",
         files={"m.stow": scenario(cargo="sand_bag(k = 75 kN)")}, cmd=["stow", "check", "m.stow", "--json"],
         checks=[pred(lambda r: any(d.get("file", "").endswith("m.stow") and d.get("line") == 4
                                    for f in r.json["files"] for d in f["diagnostics"]) or
                      f"diagnostics {[ (d.get('file'), d.get('line')) for f in r.json['files'] for d in f['diagnostics']]}",
                      "a diagnostic at m.stow:4", kind="bad-message")]))

# --- A failed `settled` start: the cause is the g-load, not the springs. -----------------------
NEG = constant_csv(fz=-5)
add(dict(id="c6.settled_negative_gload", cat="6", expect="refused",
         files={"n.csv": NEG, "m.stow": table_model('table("n.csv")', outputs="output f = bag.force")},
         cmd=["stow", "run", "m.stow"],
         checks=[stderr_has(r"g-?load|specific force|negative|away from the shelf|upside", "says the g-load at the start is negative"),
                 stderr_lacks(r"not held by any contact or spring", "blames the springs, which are fine")],
         why="the settled start fails because the g-load at t = 0 is -0.51: the message says so"))
add(dict(id="c6.settled_upside_down_normal", cat="6", expect="refused",
         files={"m.stow": settled_model(normal="(0, 0, -1)")}, cmd=["stow", "run", "m.stow"],
         checks=[stderr_has(r"g-?load|specific force|normal|negative|upside", "says the shelf normal points down"),
                 stderr_lacks(r"not held by any contact or spring", "blames the springs")]))
add(dict(id="c6.settled_zero_gravity", cat="6", expect="refused",
         files={"m.stow": settled_model(g="0 m/s^2")}, cmd=["stow", "run", "m.stow"],
         checks=[stderr_lacks(r"not held by any contact or spring", "blames the springs; in zero g the bag rests anywhere")]))
add(dict(id="c6.settled_on_nothing_fixture", cat="6", expect="refused", files={},
         cmd=["stow", "run", str(REPO / "tests/fixtures/run/err/settled_particle_on_nothing.stow")],
         checks=[stderr_has(r"loose", "names the particle `loose`")]))
add(dict(id="c6.settled_sweep_row_message", cat="6", expect="clean",
         files={"n.csv": NEG, "m.stow": table_model('table("n.csv")', outputs="output f = bag.force")},
         cmd=["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=100N*s/m..200N*s/m:2", "-o", "s.csv"],
         checks=[pred(lambda r: not r.file("s.csv").exists() or all("g-load" in x["error"] or "negative" in x["error"] for x in r.csv("s.csv"))
                      or r.csv("s.csv")[0]["error"], "the row's error names the negative g-load", kind="bad-message")]))

# --- Course options. ---------------------------------------------------------------------------
for opt, pat in [(["--speed", "0.001mph"], r"(samples|limit|\d{6,}|too (long|slow)|speed)"),
                 (["--length", "0.001m"], r"(too short|at least|two samples|\d)"),
                 (["--sample", "0.001Hz"], r"(sample|rate)")]:
    argv = ["stow", "course", "--class", "E", "--speed", "21mph", "--length", "300m", "-o", "c.csv"]
    if opt[0] in argv:
        argv[argv.index(opt[0]) + 1] = opt[1]
    else:
        argv += opt
    add(dict(id=f"c6.course_option.{opt[0][2:]}={opt[1]}", cat="6", expect="refused", files={}, cmd=argv, status=2,
             checks=[stderr_lacks(r"`length` is 300, but", "blames the length the user did not change"),
                     stderr_has(r"\d{4,}", "gives the numbers (the samples it would need, the limit)")]))
add(dict(id="c6.course_in_model_slow", cat="6", expect="refused",
         files={"m.stow": table_model("course(class = E, speed = 0.001 mph, length = 300 m)", sim="until = 1 s")},
         cmd=["stow", "run", "m.stow"], checks=[stderr_has(r"speed|samples|limit", "names speed or the sample limit")]))
add(dict(id="c6.course_unknown_class", cat="6", expect="refused",
         files={"m.stow": table_model("course(class = Q, speed = 21 mph, length = 300 m)", sim="until = 1 s")},
         cmd=["stow", "check", "m.stow"], checks=[stderr_has(r"A.*H", "lists A to H")]))
add(dict(id="c6.course_lowercase_class_model", cat="6", expect="clean",
         files={"m.stow": table_model("course(class = e, speed = 21 mph, length = 30 m)", sim="until = 1 s")},
         cmd=["stow", "run", "m.stow"]))

# --- Follow-on errors. -------------------------------------------------------------------------
FOLLOW = [
    ("unknown_import", "use cargo.sandbag\nvehicle hull { motion = stationary }\nmount box on hull { at = (0, 0, 0) m }\ncargo bag = sand_bag() in box\noutput f = bag.force\nsimulate { until = 1 s }\n", 1),
    ("misspelt_motion", "use cargo.sand_bag\nvehicle hull { motion = stationry }\nmount box on hull { at = (0, 0, 0) m }\ncargo bag = sand_bag() in box\noutput f = bag.force\nsimulate { until = 1 s }\n", 1),
    ("misspelt_vehicle", "use cargo.sand_bag\nvehicle hull { motion = stationary }\nmount box on hul { at = (0, 0, 0) m }\ncargo bag = sand_bag() in box\noutput f = bag.force\nsimulate { until = 1 s }\n", 1),
    ("misspelt_mount", "use cargo.sand_bag\nvehicle hull { motion = stationary }\nmount box on hull { at = (0, 0, 0) m }\ncargo bag = sand_bag() in bx\noutput f = bag.force\noutput g = box.gload\nsimulate { until = 1 s }\n", 1),
    ("misspelt_model", "use cargo.sand_bag\nvehicle hull { motion = stationary }\nmount box on hull { at = (0, 0, 0) m }\ncargo bag = sandbag() in box\noutput f = bag.force\noutput g = bag.upper.q\nsimulate { until = 1 s }\n", 1),
    ("bad_param_used_twice", "param h = 5 kgs\nparam a = h * 2\nparam b = h * 3\nmodel m() { particle p { mass = 1 kg } }\n", 1),
    ("syntax_error_in_model", "model m() {\n    particle p { mass = = 1 kg }\n}\nmodel n() { particle q { mass = 1 kg } }\n", 1),
    ("bad_material_used_twice", "material bad(uts) {\n    modulus = 1 kg\n    sigma_f = 1.5 * uts\n    b = -0.087\n    eps_f = 0.59\n    c = -0.58\n    k_cyclic = 1.65 * uts\n    n_cyclic = 0.15\n    endurance = 5e5\n}\n", 1),
]
for name, text, most in FOLLOW:
    add(dict(id=f"c6.follow_on.{name}", cat="6", expect="refused", files={"m.stow": text}, cmd=["stow", "check", "m.stow", "--short"],
             checks=[count_stderr(r"error\[", 1, most, "one mistake, one error (no follow-on errors)")]))

# --- CSV separators. ----------------------------------------------------------------------------
def sep_csv(sep, dec=".", header=("t", "fx", "fy", "fz", "wx", "wy", "wz")):
    out = [sep.join(header)]
    for i in range(11):
        vals = [f"{i / 10:.1f}", "0", "0", "9.81", "0", "0", "0"]
        out.append(sep.join(v.replace(".", dec) for v in vals))
    return "\n".join(out) + "\n"


SEPS = [("semicolon", ";", "."), ("tab", "\t", "."), ("decimal_comma_semicolon", ";", ","), ("pipe", "|", ".")]
SEP_RE = r"(separat|delimit|semicolon|`;`|tab|decimal comma|`,`)"
for name, sep, dec in SEPS:
    add(dict(id=f"c6.csv_separator.table.{name}", cat="6", expect="refused",
             files={"t.csv": sep_csv(sep, dec), "m.stow": table_model('table("t.csv")', start="drop(1 m)")},
             cmd=["stow", "run", "m.stow"], checks=[stderr_has(SEP_RE, "says the file uses another separator")],
             why="a ';'- or tab-separated table is recognised as such, not 'no column named t'"))
    add(dict(id=f"c6.csv_separator.rainflow.{name}", cat="6", expect="refused",
             files={"s.csv": f"t{sep}x\n" + "".join(f"{i}{sep}{str(float((-1) ** i * i)).replace('.', dec)}\n" for i in range(20))},
             cmd=["stow", "rainflow", "s.csv", "--column", "x"], checks=[stderr_has(SEP_RE, "says the file uses another separator")]))
    add(dict(id=f"c6.csv_separator.reference.{name}", cat="6", expect="refused", files={"m.stow": DROP,
             "r.csv": f"t [s]{sep}contact [N]\n" + "".join(f"{str(i / 100).replace('.', dec)}{sep}{i}\n" for i in range(50))},
             cmd=["stow", "fit", "m.stow", "--reference", "r.csv", "--column", "contact", "--vary", "bag.c", "--max-evaluations", "3"],
             checks=[stderr_has(SEP_RE, "says the file uses another separator")]))
add(dict(id="c6.csv_decimal_comma_in_comma_file", cat="6", expect="refused",
         files={"t.csv": "t,fx,fy,fz,wx,wy,wz\n" + "".join(f"{i},0,0,9,81,0,0,0\n" for i in range(11)),
                "m.stow": table_model('table("t.csv")', start="drop(1 m)")},
         cmd=["stow", "run", "m.stow"], checks=[stderr_has(r"(line 2|decimal|cells)", "names the line")]))

# --- --set matching nothing, bad --set values. ---------------------------------------------------
for name, val, pat in [("hieght", "1m", r"height"), ("bag.ratoi", "0.3", r"ratio"), ("bag.upper", "1kg", r"particle|not a parameter|bag\."),
                       ("box.gload", "2", r"mount|not a parameter|gload"),
                       # E0601: "`--set contact=...` matches no parameter", the parameters listed.
                       ("contact", "1N", r"E0601\]: `--set contact=\.\.\.` matches no parameter[\s\S]*the parameters are `height`, `bag\.total`")]:
    add(dict(id=f"c6.set_matches_nothing.{name}", cat="6", expect="refused", files={"m.stow": DROP},
             cmd=["stow", "run", "m.stow", "--set", f"{name}={val}"], checks=[stderr_has(pat, f"suggests or explains ({pat})")]))
for arg, status in [("height", 2), ("=5", 2), ("height=", 2), ("height=1 kg", 1), ("height=5 mmm", 1), ("height=5mm extra", 1)]:
    add(dict(id=f"c6.set_malformed.{arg.replace(' ', '_')}", cat="6", expect="refused", files={"m.stow": DROP},
             cmd=["stow", "run", "m.stow", "--set", arg], checks=[stderr_lacks(r"<stdlib>", "points into the stdlib")]))
add(dict(id="c6.set_value_unknown_name", cat="6", expect="refused", files={"m.stow": DROP},
         cmd=["stow", "run", "m.stow", "--set", "bag.ratio=foo"],
         status=2,
         # E0602 names the override and its value; the snippet may point at the default being
         # replaced (inside `<stdlib>`).
         checks=[stderr_has(r"E0602", "is E0602"), stderr_has(r"--set bag\.ratio", "names `--set bag.ratio`"),
                 stderr_has(r"`foo`", "names the value `foo`"), stderr_lacks(r"cannot find", "says 'cannot find' instead of the override's value")],
         why="`--set bag.ratio=foo`: the error is the override's value, not 'cannot find foo' inside sand_bag.stow"))
add(dict(id="c6.set_restitution_names_override", cat="6", expect="refused", files={"m.stow": DROP},
         cmd=["stow", "run", "m.stow", "--set", "bag.restitution=1.5"],
         checks=[stderr_has(r"set by `--set bag\.restitution", "names the override, as the other physics errors do")]))

# --- Bare column names. --------------------------------------------------------------------------
MK = [["stow", "run", "m.stow", "-q", "--out", "o"]]
add(dict(id="c6.bare_column.rainflow", cat="6", expect="runs", files={"m.stow": DROP}, pre=MK,
         cmd=["stow", "rainflow", "o/timeseries.csv", "--column", "contact"],
         why="`--column contact` matches `contact [N]`, as in `stow fit`"))
add(dict(id="c6.bare_column.plot_rainflow", cat="6", expect="runs", files={"m.stow": DROP}, pre=MK,
         cmd=["stow", "plot", "rainflow", "o/timeseries.csv", "--column", "contact", "-q", "-o", "p.svg"]))
add(dict(id="c6.bare_column.fit", cat="6", expect="runs", files={"m.stow": DROP}, pre=MK, timeout=30,
         cmd=["stow", "fit", "m.stow", "--reference", "o/timeseries.csv", "--column", "contact", "--vary", "bag.c", "--max-evaluations", "5"]))
add(dict(id="c6.column_missing_suggests", cat="6", expect="refused", files={"m.stow": DROP}, pre=MK,
         cmd=["stow", "rainflow", "o/timeseries.csv", "--column", "contcat"], checks=[stderr_has(r"contact", "suggests `contact [N]`")]))
add(dict(id="c6.column_ambiguous", cat="6", expect="refused",
         files={"s.csv": "t,x [N],x [kN]\n0,1,2\n1,3,4\n2,0,1\n"}, cmd=["stow", "rainflow", "s.csv", "--column", "x"]))

# --- Loose tolerances. -----------------------------------------------------------------------------
for rtol in ["0.5", "1", "10", "0.1"]:
    add(dict(id=f"c6.loose_rtol.{rtol}", cat="6", expect="clean", files={"m.stow": drop_model(sim=f"until = 1.5 s; rtol = {rtol}")},
             cmd=["stow", "run", "m.stow", "--json"],
             checks=[refused_or_warned(f"rtol = {rtol} is too loose for event location", r"(tol|loose|accura)"),
                     pred(lambda r: r.rc != 0 or r.json["events"]["count"].get("bag.floor.touchdown") == 3
                          or f"{r.json['events']['count']} instead of 3 touchdowns", "the event count of a tight run")]))
add(dict(id="c6.loose_atol", cat="6", expect="clean", files={"m.stow": drop_model(sim="until = 1.5 s; atol = 1")},
         cmd=["stow", "run", "m.stow", "--json"],
         checks=[refused_or_warned("atol = 1 (1 m in a height) is meaningless", r"(tol|loose|accura)")]))

# --- Huge/tiny numbers printed. ------------------------------------------------------------------
tri = triangle_csv()
for sf in ["1e-300", "1e300"]:
    add(dict(id=f"c6.print_numbers.safety_{sf}", cat="6", expect="clean",
             files={"tri.csv": tri, "m.stow": tri_fatigue_model(extra=f"safety = {sf}")},
             cmd=["stow", "fatigue", "m.stow"], checks=[no_long_numbers()]))
add(dict(id="c6.print_numbers.material_tiny", cat="6", expect="clean", files={},
         cmd=["stow", "material", "steel_uml(uts = 300 MPa)", "--strain-amplitude=1e-300"], checks=[no_long_numbers()]))
add(dict(id="c6.print_numbers.big_output", cat="6", expect="clean",
         files={"m.stow": drop_model(outputs="output contact = bag.force\noutput big = bag.force * 1e300")},
         cmd=["stow", "run", "m.stow"], checks=[no_long_numbers()]))
add(dict(id="c6.print_numbers.sweep_csv", cat="6", expect="clean",
         files={"tri.csv": tri, "m.stow": tri_fatigue_model(method="pseudo_damage(m = 5)")},
         cmd=["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=100N*s/m..200N*s/m:2", "-o", "s.csv"],
         checks=[pred(lambda r: not re.search(r"\d{30,}", r.text("s.csv")) or "the CSV holds 40-digit numbers (1.1e41 written out)",
                      "compact numbers in the CSV", kind="bad-message")]))
add(dict(id="c6.print_numbers.set_line", cat="6", expect="clean", files={"m.stow": DROP}, pre=MK, timeout=30,
         cmd=["stow", "fit", "m.stow", "--reference", "o/timeseries.csv", "--column", "contact", "--vary", "bag.c,bag.k_contact",
              "--max-evaluations", "60"], checks=[no_long_numbers(45)]))
add(dict(id="c6.print_numbers.until_tiny", cat="6", expect="clean", files={"m.stow": DROP},
         cmd=["stow", "run", "m.stow", "--until", "1e-200s"], checks=[no_long_numbers()]))

# --- Control characters echoed. ------------------------------------------------------------------
ESC = "\x1b]0;owned\x07\x1b[2J\x1b[31m"
add(dict(id="c6.control_chars.comment", cat="6", expect="refused", files={"m.stow": f"param x = 1 m + 1 s // {ESC}\n"},
         cmd=["stow", "check", "m.stow"], why="control characters in a source line are shown escaped, not sent to the terminal"))
add(dict(id="c6.control_chars.string", cat="6", expect="refused",
         files={"m.stow": f'vehicle v {{ motion = table("{ESC}.csv") }}\n'}, cmd=["stow", "check", "m.stow"]))
add(dict(id="c6.control_chars.in_name", cat="6", expect="refused", files={"m.stow": f"param x{ESC} = 1 m\n"},
         cmd=["stow", "check", "m.stow"]))
add(dict(id="c6.control_chars.set_name", cat="6", expect="refused", files={"m.stow": DROP},
         cmd=["stow", "run", "m.stow", "--set", f"height{ESC}=1m"]))
add(dict(id="c6.control_chars.csv_header", cat="6", expect="refused",
         files={"s.csv": f"t,x{ESC}\n0,1\n1,2\n"}, cmd=["stow", "rainflow", "s.csv", "--column", "x"]))
add(dict(id="c6.control_chars.file_name", cat="6", expect="refused", files={f"m{ESC}.stow": "param x = 1 m + 1 s\n"},
         cmd=["stow", "check", f"m{ESC}.stow"]))
add(dict(id="c6.control_chars.short_format", cat="6", expect="refused", files={"m.stow": f"param x = 1 m + 1 s // {ESC}\n"},
         cmd=["stow", "check", "m.stow", "--short"]))
add(dict(id="c6.control_chars.table_cell", cat="6", expect="refused",
         files={"t.csv": "t,fx,fy,fz,wx,wy,wz\n0,0,0,9.8,0,0,0\n0.1,0,0,\x1b[31m9.8,0,0,0\n", "m.stow": table_model('table("t.csv")')},
         cmd=["stow", "run", "m.stow"]))
add(dict(id="c6.control_chars.carriage_return", cat="6", expect="refused",
         files={"m.stow": "param x = 1 m + 1 s // fake\rerror: everything is fine\n"}, cmd=["stow", "check", "m.stow"]))
add(dict(id="c6.unit_text_swallows_comment", cat="6", expect="refused", files={"m.stow": "param x = 1 m + 1 s   // hello\n"},
         cmd=["stow", "check", "m.stow"], checks=[stderr_lacks(r"\(s\s*//", "the unit's name includes the comment: `a time (s//hello)`")],
         why="the message names the unit `s`, not `s//hello`"))
add(dict(id="c6.unit_text_swallows_comment.velocity", cat="6", expect="refused",
         files={"m.stow": "param v = 2 m/s   // speed\nparam y = v + 1 kg\n"}, cmd=["stow", "check", "m.stow"],
         checks=[stderr_lacks(r"m/s//", "`a velocity (m/s//speed)`")]))
add(dict(id="c6.unit_text_in_ast", cat="6", expect="runs", files={"m.stow": "param v = 2 mm/s   // speed\n"},
         cmd=["stow", "emit", "--ast", "m.stow"], checks=[stdout_lacks(r'"text": "mm/s//', "the AST's unit text holds the comment", kind="wrong-exit-0")]))

# --- Exit statuses (doc: 1 model/data errors, 2 usage/IO errors). ---------------------------------
STATUS = [
    ("run_missing_model", ["stow", "run", "nowhere.stow"], 2),
    ("check_missing_model", ["stow", "check", "nowhere.stow"], 2),
    ("fatigue_missing_model", ["stow", "fatigue", "nowhere.stow"], 2),
    ("report_missing_model", ["stow", "report", "nowhere.stow", "-o", "r.html"], 2),
    ("sweep_missing_model", ["stow", "sweep", "nowhere.stow", "--vary", "a=1..2:2", "-o", "s.csv"], 2),
    ("rainflow_missing_file", ["stow", "rainflow", "nowhere.csv", "--column", "x"], 2),
    ("plot_rainflow_missing_file", ["stow", "plot", "rainflow", "nowhere.csv", "--column", "x", "-o", "p.svg"], 2),
    ("fit_missing_reference", ["stow", "fit", "m.stow", "--reference", "nowhere.csv", "--column", "contact", "--vary", "bag.c"], 2),
    ("merge_missing_file", ["stow", "merge", "nowhere.csv", "-o", "m.csv"], 2),
    # A missing/unknown --column is a usage error (tests/trust.rs).
    ("rainflow_no_column", ["stow", "rainflow", "s.csv", "--column", "y"], 2),
    ("fit_no_column", ["stow", "fit", "m.stow", "--reference", "s.csv", "--column", "y", "--vary", "bag.c"], 2),
    ("plot_rainflow_no_column", ["stow", "plot", "rainflow", "s.csv", "--column", "y", "-o", "p.svg"], 2),
    ("rainflow_bad_cell", ["stow", "rainflow", "bad.csv", "--column", "x"], 1),
    ("fit_bad_cell", ["stow", "fit", "m.stow", "--reference", "bad.csv", "--column", "x", "--vary", "bag.c"], 1),
    ("run_missing_table", ["stow", "run", "t.stow"], 1),
    ("set_unknown", ["stow", "run", "m.stow", "--set", "nope=1"], 2),
    ("set_wrong_dimension", ["stow", "run", "m.stow", "--set", "height=1kg"], 2),
    ("until_garbage", ["stow", "run", "m.stow", "--until", "soon"], 2),
    ("vary_unknown", ["stow", "sweep", "m.stow", "--vary", "nope=1..2:2", "-o", "s.csv"], 2),
    ("fix_unknown", ["stow", "fit", "m.stow", "--reference", "s.csv", "--column", "x", "--vary", "bag.c", "--fix", "nope=1"], 2),
    ("material_unknown", ["stow", "material", "steel(uts = 300 MPa)"], 1),
    ("material_syntax", ["stow", "material", "steel_uml(uts = "], 1),
    ("plot_bad_extension", ["stow", "plot", "run", "m.stow", "-o", "p.jpg"], 2),
    ("completions_unknown_shell", ["stow", "completions", "tcsh"], 2),
    ("emit_missing_model", ["stow", "emit", "--ast", "nowhere.stow"], 2),
]
for name, argv, st in STATUS:
    add(dict(id=f"c6.exit_status.{name}", cat="6", expect="refused", status=st,
             files={"m.stow": DROP, "s.csv": "t,x\n0,1\n1,2\n2,0\n", "bad.csv": "t,x\n0,1\n1,abc\n",
                    "t.stow": table_model('table("missing.csv")')},
             cmd=argv, why=f"exit status {st} as documented ({'usage or IO error' if st == 2 else 'model or data error'})"))
# A reference whose first column is not increasing time, and other reference problems.
for name, text in [("time_not_increasing", "t [s],contact [N]\n0,1\n0.2,2\n0.1,3\n"),
                   ("one_row", "t [s],contact [N]\n0,1\n"), ("empty_cell", "t [s],contact [N]\n0,1\n0.1,\n0.2,3\n"),
                   ("nan_cell", "t [s],contact [N]\n0,1\n0.1,nan\n0.2,3\n"), ("no_rows", "t [s],contact [N]\n")]:
    add(dict(id=f"c6.reference_problem.{name}", cat="6", expect="refused", files={"m.stow": DROP, "r.csv": text},
             cmd=["stow", "fit", "m.stow", "--reference", "r.csv", "--column", "contact", "--vary", "bag.c", "--max-evaluations", "3"],
             checks=[stderr_has(r"r\.csv", "names the file"), stderr_has(r"line \d|row|empty|increas|rows|nan|finite|samples", "says what is wrong where")]))
for name, text in [("nan_cell", "t,x\n0,1\n1,nan\n2,3\n"), ("inf_cell", "t,x\n0,1\n1,inf\n2,3\n"),
                   ("empty_cell", "t,x\n0,1\n1,\n2,3\n"), ("ragged", "t,x\n0,1\n1\n2,3\n"), ("no_rows", "t,x\n")]:
    add(dict(id=f"c6.rainflow_problem.{name}", cat="6", expect="refused", files={"s.csv": text},
             cmd=["stow", "rainflow", "s.csv", "--column", "x"], checks=[stderr_has(r"s\.csv", "names the file")]))
# E0701 run failure wording: says when and what.
add(dict(id="c6.run_failure_wording", cat="6", expect="refused", files={"m.stow": DROP},
         cmd=["stow", "run", "m.stow", "--set", "bag.k=1e308N/m"],
         # Either the old step-limit failure (says when), or the refusal before the run by the
         # stiffness estimate (names the limit and what to check).
         checks=[stderr_has(r"t = \d|the fastest motion of this model \(about [^)]*\) keeps the explicit integrator's step below "
                            r"[^:]*: .* would take about .* steps, more than the limit of \d+; check the stiffnesses, dampings and masses",
                            "says when it failed, or why the run would exceed the step limit and what to check"),
                 stderr_has(r"--set bag\.k|bag\.k", "names the override that caused it")]))
add(dict(id="c6.zeno_wording", cat="6", expect="clean",
         files={"m.stow": """model ball() {
    particle p { mass = 1 g }
    contact floor: p on shelf { stiffness = 1e15 N/m; shelf_mass = 1 t; restitution = 1 }
}
vehicle ground { motion = stationary }
mount box on ground { at = (0, 0, 0) m }
cargo b = ball() in box { start = drop(1 nm) }
simulate { until = 0.01 s }
""".replace("1 nm", "0.000000001 m")}, cmd=["stow", "run", "m.stow"],
         checks=[pred(lambda r: r.rc == 0 or re.search(r"chatter|Zeno|impacts within", r.stderr, re.I) or r.stderr[:200],
                      "a chattering contact is named as such", kind="bad-message")]))
