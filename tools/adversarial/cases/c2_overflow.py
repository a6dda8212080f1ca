"""Category 2: arithmetic overflow and non-finite values reaching a result: huge or tiny
times and tolerances, outputs that become NaN or infinite mid-run, extreme vectors and
material inputs."""

import re

from lib import *  # noqa: F403

CASES = []
add = CASES.append

DROP = drop_model()

# --until: huge values must be refused quickly (the sample count overflows), not hang.
for u in ["1e17s", "1e16s", "1e19s", "1e20s", "1e300s", "1e30h", "18446744073709551616s", "1e12s"]:
    add(dict(id=f"c2.until.{u}", cat="2", expect="refused", files={"m.stow": DROP},
             cmd=["stow", "run", "m.stow", "--until", u], timeout=20,
             why="a run of that length is refused up front with the size it would have (as for 1e6 s)"))
add(dict(id="c2.until.1e17s_force", cat="2", expect="clean", files={"m.stow": DROP},
         cmd=["stow", "run", "m.stow", "--until", "1e17s", "--force"], timeout=20,
         why="refused or bounded even with --force"))
for u in ["-1s", "0s", "nan", "inf", "1e400s", "abc", "1 kg"]:
    add(dict(id=f"c2.until_bad.{u.replace(' ', '')}", cat="2", expect="refused", files={"m.stow": DROP},
             cmd=["stow", "run", "m.stow", "--until", u], status=2))

# simulate block extremes.
SIMS = [
    ("sample_1e-20s", "until = 1 s; sample = 1e-20 s", "refused"),
    ("sample_1e-300s", "until = 1 s; sample = 1e-300 s", "refused"),
    ("sample_1e-9s", "until = 1 s; sample = 1e-9 s", "refused"),
    ("sample_1e20Hz", "until = 1 s; sample = 1e20 Hz", "refused"),
    ("sample_longer_than_run", "until = 1 s; sample = 10 s", "clean"),
    ("max_step_1e-12s", "until = 1 s; max_step = 1e-12 s", "refused"),
    ("max_step_1e-300s", "until = 1 s; max_step = 1e-300 s", "refused"),
    ("max_step_1e-9s", "until = 1 s; max_step = 1e-9 s", "refused"),
    ("until_1e300_sample_1e299", "until = 1e300 s; sample = 1e299 s", "refused"),
    ("until_1e17_sample_1e10", "until = 1e17 s; sample = 1e10 s", "refused"),
    ("until_1e9_sample_1e6", "until = 1e9 s; sample = 1e6 s", "refused"),
    ("rtol_1e-300", "until = 1 s; rtol = 1e-300", "warn"),
    ("atol_1e-300", "until = 1 s; atol = 1e-300; rtol = 1e-300", "warn"),
    ("rtol_1e-20", "until = 1 s; rtol = 1e-20", "warn"),
    ("rtol_0", "until = 1 s; rtol = 0", "refused"),
    ("atol_negative", "until = 1 s; atol = -1e-9", "refused"),
    ("sample_0", "until = 1 s; sample = 0 s", "refused"),
    ("until_1e-300", "until = 1e-300 s", "clean"),
]
for name, sim, exp in SIMS:
    warn = [refused_or_warned("a tolerance below machine precision is refused or reported as clamped", r"(tol|precision)")] if exp == "warn" else []
    add(dict(id=f"c2.simulate.{name}", cat="2", expect="clean" if exp == "warn" else exp, files={"m.stow": drop_model(sim=sim)},
             cmd=["stow", "run", "m.stow", "--json"], timeout=20,
             checks=warn + [finite_json(), pred(lambda r: r.rc != 0 or r.json["outputs"]["contact"]["max"] > 1000
                                         or r.json["t_end"] < 0.2 or "the impact (about 3.9 kN) is missing from the result",
                                         "the drop's impact in the result")],
             why="an impossible resolution is refused quickly (a step limit or a size estimate), never a hang or an empty result"))

# Outputs that become NaN or infinite during the run.
NANS = [
    ("sqrt_negative", "output r = sqrt(bag.lower.q / 1 m)"),
    ("ln_zero_force", "output lg = ln(bag.force / 1 N)"),
    ("inverse_height", "output inv = 1 N*m / bag.lower.q"),
    ("division_by_force", "output d = 1 N^2 / bag.force"),
    ("exp_overflow", "output e = exp(bag.force / 1 N)"),
    ("pow_overflow", "output p = (bag.force / 1 mN) ^ 12 * 1e300"),
    ("tan_pole", "output t = tan(3.14159265358979 / 2 + bag.lower.q / 1 km)"),
    ("ln_negative", "output l = ln(bag.lower.q / 1 m)"),
]
for name, out in NANS:
    add(dict(id=f"c2.output_nan.{name}", cat="2", expect="clean",
             files={"m.stow": drop_model(outputs=f"output contact = bag.force\n{out}", sim="until = 0.5 s")},
             cmd=["stow", "run", "m.stow", "--json"],
             checks=[finite_json()],
             why="an output that becomes NaN or infinite is an error that says when (like E0701 for states), not a summary of NaN"))
    add(dict(id=f"c2.output_nan_text.{name}", cat="2", expect="clean",
             files={"m.stow": drop_model(outputs=f"output contact = bag.force\n{out}", sim="until = 0.5 s")},
             cmd=["stow", "run", "m.stow"], checks=[finite_text()]))
add(dict(id="c2.output_nan.in_fatigue_stress", cat="2", expect="clean",
         files={"tri.csv": triangle_csv(), "m.stow": tri_fatigue_model(stress="100 MPa * sqrt(box.gload - 1)")},
         cmd=["stow", "fatigue", "m.stow", "--json"],
         checks=[json_pred("fatigue.f.cases.f.damage", lambda x: isinstance(x, float) and math.isfinite(x), "a finite damage")],
         why="a NaN stress history is an error, not a damage"))
add(dict(id="c2.output_nan.sweep_row", cat="2", expect="clean",
         files={"m.stow": drop_model(outputs="output contact = bag.force\noutput r = sqrt(bag.lower.q / 1 m)", sim="until = 0.5 s")},
         cmd=["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=300N*s/m..400N*s/m:2", "-o", "s.csv"],
         checks=[csv_pred("s.csv", lambda rows: all(r["error"] or "nan" not in (r.get("r.rms [-]", "") or "").lower() for r in rows)
                          or f"rows with NaN measures and no error: {rows[0]}", "no NaN measure in a row without error")]))

# Mount normals with extreme components (a direction is a direction).
NORMALS = [
    ("1e300_all", "(1e300, 1e300, 1e300)", 1 / math.sqrt(3)),
    ("1e300_z", "(0, 0, 1e300)", 1.0),
    ("1e200_z", "(0, 0, 1e200)", 1.0),
    ("1e-170_z", "(0, 0, 1e-170)", 1.0),
    ("1e-300_z", "(0, 0, 1e-300)", 1.0),
    ("1e-200_xz", "(1e-200, 0, 1e-200)", 1 / math.sqrt(2)),
    ("mixed_scale", "(1e-200, 0, 1)", 1.0),
]
for name, n, cos in NORMALS:
    add(dict(id=f"c2.normal_drop.{name}", cat="2", expect="runs",
             files={"m.stow": drop_model(normal=n, outputs="output contact = bag.force\noutput gl = box.gload")},
             cmd=["stow", "run", "m.stow", "--json"],
             checks=[json_close("outputs.gl.mean", 9.81 * cos / 9.80665, rel=1e-6),
                     json_close("events.first_touchdown", t_touchdown(0.05, 9.81 * cos), rel=1e-5)],
             why=f"the normal {n} is the direction with cos = {cos:.4f} to gravity"))
    add(dict(id=f"c2.normal_settled.{name}", cat="2", expect="runs",
             files={"m.stow": settled_model(normal=n)},
             cmd=["stow", "run", "m.stow", "--json"],
             checks=[json_close("outputs.contact.mean", SETTLED_BAG * cos, rel=1e-6)]))
add(dict(id="c2.normal.nan_via_zero_div", cat="2", expect="refused",
         files={"m.stow": drop_model(normal="(0, 0, 1e300 * 1e300)")}, cmd=["stow", "run", "m.stow"]))
add(dict(id="c2.mount_at.huge_rotating", cat="2", expect="clean",
         files={"w.csv": constant_csv(w=(0, 0, 2)), "m.stow": table_model('table("w.csv")', at="(1e300, 0, 0) m", normal="(1, 0, 0)",
                                                                       start="drop(1 m)")},
         cmd=["stow", "run", "m.stow", "--json"], checks=[finite_json()],
         why="an infinite centripetal load is refused, not summarised"))

# --set with extreme values.
for name, val, exp in [("bag.total", "1e-300kg", "clean"), ("bag.total", "1e300kg", "clean"), ("bag.k", "1e300N/m", "clean"),
                       ("bag.c", "1e300N*s/m", "clean"), ("height", "1e-300m", "clean"), ("bag.k_contact", "1e-300N/m", "clean"),
                       ("bag.ratio", "1e-300", "clean"), ("height", "1e300m", "runs")]:
    add(dict(id=f"c2.set_extreme.{name}={val}", cat="2", expect=exp, files={"m.stow": DROP},
             cmd=["stow", "run", "m.stow", "--json", "--set", f"{name}={val}"], checks=[finite_json()]))
for val in ["nan", "inf", "-inf", "1e400", "NaN"]:
    # nan/inf/NaN are E0602, naming the override and its value (the snippet may point at the
    # default being replaced, inside `<stdlib>`); -inf and 1e400 fail earlier, at the --set text.
    chk = ([stderr_has(r"E0602", "is E0602"), stderr_has(r"--set bag\.ratio", "names `--set bag.ratio`"),
            stderr_has(rf"`{re.escape(val)}`", f"names the value `{val}`")] if val in ("nan", "inf", "NaN") else
           [stderr_lacks(r"<stdlib>", "points into the library instead of at the --set value"),
            stderr_has(r"--set bag\.ratio", "points at the --set value")])
    add(dict(id=f"c2.set_nonfinite.{val}", cat="2", expect="refused", files={"m.stow": DROP},
             cmd=["stow", "run", "m.stow", "--set", f"bag.ratio={val}"], status=2, checks=chk,
             why="a non-finite override is an invalid --set value (E0602, exit 2), naming the override and its value"))

# material / fatigue core with invalid amplitudes.
MAT = "steel_uml(uts = 300 MPa)"
for val in ["-0.002", "nan", "NaN", "inf", "-inf", "1e-300", "0", "5", "1e300"]:
    exp = "refused" if val in ("-0.002", "nan", "NaN", "inf", "-inf") else "clean"
    add(dict(id=f"c2.material.strain_amplitude={val}", cat="2", expect=exp, files={},
             cmd=["stow", "material", MAT, f"--strain-amplitude={val}"],
             checks=[no_long_numbers(), finite_text()],
             why="a strain amplitude must be a finite number in (0, 1): a negative or NaN amplitude has no life"))
for val in ["-2MPa", "0MPa", "1e-300MPa", "1e300MPa", "nan MPa"]:
    exp = "refused" if val in ("-2MPa", "nan MPa") else "clean"
    add(dict(id=f"c2.material.swt={val.replace(' ', '')}", cat="2", expect=exp, files={},
             cmd=["stow", "material", MAT, f"--swt={val}"], checks=[no_long_numbers(), finite_text()]))
for mat in ["steel_uml(uts = 1e300 MPa)", "steel_uml(uts = 1e-300 MPa)", "steel_uml(uts = 300 MPa, e = 1e300 GPa)"]:
    add(dict(id=f"c2.material.extreme.{mat.replace(' ', '')}", cat="2", expect="clean", files={},
             cmd=["stow", "material", mat, "--strain-amplitude=0.002"], checks=[finite_text(), no_long_numbers()]))
# Fatigue with an enormous stress.
tri = triangle_csv()
for st in ["1e300 MPa * box.gload", "1e-300 Pa * box.gload"]:
    for meth in ["stress_life(s_d = 20 MPa, n_d = 1e6, k = 5)", "strain_life"]:
        add(dict(id=f"c2.fatigue.extreme_stress.{st.split()[0]}.{meth.split('(')[0]}", cat="2", expect="clean",
                 files={"tri.csv": tri, "m.stow": tri_fatigue_model(method=meth, stress=st, material="material = steel_uml(uts = 300 MPa)" if meth == "strain_life" else "")},
                 cmd=["stow", "fatigue", "m.stow", "--json"],
                 checks=[json_pred("fatigue.f.cases.f.damage", lambda x: x is not None and math.isfinite(x), "a finite damage")]))
# Rainflow over values near the float limit.
add(dict(id="c2.rainflow.range_overflow", cat="2", expect="clean",
         files={"s.csv": "t,x\n0,-1.5e308\n1,1.5e308\n2,-1.5e308\n3,1.5e308\n"},
         cmd=["stow", "rainflow", "s.csv", "--column", "x", "--json"], checks=[finite_json()],
         why="a range that overflows to infinity is reported, not counted as inf"))
add(dict(id="c2.rainflow.huge_values_text", cat="2", expect="clean",
         files={"s.csv": "t,x\n0,-1e300\n1,1e300\n2,-1e300\n3,1e300\n"},
         cmd=["stow", "rainflow", "s.csv", "--column", "x"], checks=[finite_text(), no_long_numbers()]))
# Sweep grids whose spacing overflows.
add(dict(id="c2.sweep.grid_span_overflow", cat="2", expect="clean", files={"m.stow": DROP},
         cmd=["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=-1.7e308N*s/m..1.7e308N*s/m:3", "-o", "s.csv"],
         checks=[csv_pred("s.csv", lambda rows: all(r["error"] or "nan" not in r["bag.c [N*s/m]"].lower() for r in rows), "no NaN grid value")]))
add(dict(id="c2.sweep.normal_sd_huge", cat="2", expect="clean", files={"m.stow": DROP},
         cmd=["stow", "sweep", "m.stow", "-q", "--sample", "bag.ratio=normal(0.4, 1e308)", "--samples", "4", "-o", "s.csv"]))
for bad in ["--samples=0", "--samples=-1", "--seed=-1", "--seed=18446744073709551616", "--shard=0/4", "--shard=5/4",
            "--shard=1/0", "--shard=1/99999999999999999999", "--jobs=-1", "--samples=1.5"]:
    add(dict(id=f"c2.sweep.bad_option{bad}", cat="2", expect="refused", files={"m.stow": DROP}, status=2,
             cmd=["stow", "sweep", "m.stow", "-q", "--sample", "bag.c=uniform(100N*s/m, 500N*s/m)", "--samples", "3", bad, "-o", "s.csv"]))
# Literal limits in the language.
for name, expr in [("pow_overflow", "10 ^ 400"), ("exp_overflow", "exp(1000)"), ("mul_overflow", "1e200 * 1e200"),
                   ("sub_normal_literal", "1e-320"), ("tower", "2 ^ 3 ^ 2 ^ 3"), ("neg_zero_div", "1 / (0 - 0)"),
                   ("deg_huge", "sin(1e300 deg)")]:
    add(dict(id=f"c2.literal.{name}", cat="2", expect="clean",
             files={"m.stow": f"param x = {expr}\nmodel m() {{ particle p {{ mass = x * 1 kg }} }}\n"},
             cmd=["stow", "check", "m.stow", "--json"],
             checks=[pred(lambda r: r.rc != 0 or "E0309" in r.stdout or "E0104" in r.stdout or json.loads(r.stdout)["files"][0]["errors"] > 0
                          or expr in ("2 ^ 3 ^ 2 ^ 3",), "an infinite or NaN constant is E0309")]))
# A subnormal mass (the fixture's infinite acceleration) is refused before the run, not after.
add(dict(id="c2.subnormal_mass", cat="2", expect="refused",
         files={"m.stow": one_dof(m="1e-320 kg", k="1e10 N/m", start="drop(1 mm)")}, cmd=["stow", "run", "m.stow"]))
# course with extreme options.
for opt in [["--speed", "1e300mph"], ["--length", "1e-300m"], ["--sample", "1e-300Hz"], ["--speed", "1e-300 m/s"],
            ["--seed", "18446744073709551615"]]:
    base = {"--class": "E", "--speed": "21mph", "--length": "20m"}
    argv = ["stow", "course", "-q", "-o", "c.csv"]
    for k, v in base.items():
        if k != opt[0]:
            argv += [k, v]
    argv += opt
    add(dict(id=f"c2.course.{opt[0][2:]}={opt[1]}", cat="2", expect="clean", files={}, cmd=argv,
             checks=[pred(lambda r: r.rc != 0 or "nan" not in r.text("c.csv").lower(), "no NaN in the course")]))

# Figures with non-finite or degenerate data.
NANM = drop_model(outputs="output contact = bag.force\noutput r = sqrt(bag.lower.q / 1 m)\noutput lg = ln(bag.force / 1 N)", sim="until = 0.5 s")
for ext in ("svg", "png"):
    add(dict(id=f"c2.plot.nan_output.{ext}", cat="2", expect="clean", files={"m.stow": NANM},
             cmd=["stow", "plot", "run", "m.stow", "-q", "-o", f"p.{ext}"],
             checks=[refused_or_warned("a curve with NaN and -inf samples is drawn silently", r"(nan|finite|inf)")]))
    add(dict(id=f"c2.plot.zero_damage.{ext}", cat="2", expect="clean",
             files={"w.csv": constant_csv(), "m.stow": tri_fatigue_model(table='table("w.csv")')},
             cmd=["stow", "plot", "fatigue", "m.stow", "-q", "-o", f"p.{ext}"]))
    add(dict(id=f"c2.plot.constant_output.{ext}", cat="2", expect="clean", files={"m.stow": settled_model()},
             cmd=["stow", "plot", "run", "m.stow", "-q", "-o", f"p.{ext}"]))
    add(dict(id=f"c2.plot.rainflow_inf_range.{ext}", cat="2", expect="clean",
             files={"s.csv": "t,x\n0,-1.5e308\n1,1.5e308\n2,-1.5e308\n3,1.5e308\n"},
             cmd=["stow", "plot", "rainflow", "s.csv", "--column", "x", "-q", "-o", f"p.{ext}"]))
    add(dict(id=f"c2.plot.material_extreme.{ext}", cat="2", expect="clean", files={},
             cmd=["stow", "plot", "material", "steel_uml(uts = 1e-300 MPa)", "-q", "-o", f"p.{ext}"]))
add(dict(id="c2.report.nan_output", cat="2", expect="clean", files={"m.stow": NANM},
         cmd=["stow", "report", "m.stow", "-q", "-o", "r.html"],
         checks=[pred(lambda r: r.rc != 0 or not re.search(r">\s*(NaN|-?inf)\s*<", r.text("r.html")) or "the report's tables show NaN/inf",
                      "no NaN in the report", kind="wrong-exit-0")]))
