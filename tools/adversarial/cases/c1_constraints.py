"""Category 1: physical constraints must hold on every path: a model file, `run --set`,
`sweep --vary/--sample`, `fit --vary` bounds and trial points, `fit --fix`, Monte Carlo draws."""

from lib import *  # noqa: F403

CASES = []
add = CASES.append

DROP = drop_model()
REF = [["stow", "run", "m.stow", "-q", "--out", "ref"]]
FIT = ["stow", "fit", "m.stow", "--reference", "ref/timeseries.csv", "--column", "contact", "--max-evaluations", "40", "--json"]

# (name, --set value, predicate on the SI value that marks it unphysical, documented rule)
BAD = [
    ("bag.c", "-350N*s/m", "damping must not be negative (E0402)"),
    ("bag.c_contact", "-2000N*s/m", "contact damping must not be negative (E0402)"),
    ("bag.restitution", "1.5", "restitution must lie in [0, 1] (E0405)"),
    ("bag.restitution", "-0.5", "restitution must lie in [0, 1] (E0405)"),
    ("height", "-10mm", "a drop height must not be negative (E0402)"),
    ("bag.k_contact", "0N/m", "contact stiffness must be positive (E0401)"),
    ("bag.k_contact", "-531kN/m", "contact stiffness must be positive (E0401)"),
    ("bag.k", "-75kN/m", "spring stiffness must be positive (E0401)"),
    ("bag.shelf_mass", "-1kg", "shelf mass must not be negative (E0402)"),
    ("bag.ratio", "2", "masses must be positive (E0401)"),
    ("bag.ratio", "0", "masses must be positive (E0401)"),
    ("bag.total", "-91kg", "masses must be positive (E0401)"),
    ("bag.total", "0kg", "masses must be positive (E0401)"),
]

for name, value, rule in BAD:
    tag = f"{name}={value}".replace("*", "").replace("/", "_")
    add(dict(id=f"c1.run_set.{tag}", cat="1", expect="refused", files={"m.stow": DROP},
             cmd=["stow", "run", "m.stow", "--set", f"{name}={value}"], why=rule,
             checks=[stderr_has(r"set by `--set|--set " + re.escape(name), "names the override")]))
    add(dict(id=f"c1.fatigue_set.{tag}", cat="1", expect="refused", files={"m.stow": DROP},
             cmd=["stow", "fatigue", "m.stow", "--set", f"{name}={value}"], why=rule))

# sweep --vary: every unphysical grid point must be an error row (or the sweep refused).
GRID = [
    ("bag.c", "-500N*s/m..500N*s/m:3", lambda x: x < 0, "negative damping"),
    ("bag.c_contact", "-2000N*s/m..2000N*s/m:3", lambda x: x < 0, "negative contact damping"),
    ("bag.restitution", "0..2:3", lambda x: x > 1, "restitution above 1"),
    ("bag.restitution", "-1..0:2", lambda x: x < 0, "restitution below 0"),
    ("height", "-0.05m..0.05m:3", lambda x: x < 0, "negative drop height"),
    ("bag.k_contact", "0N/m..1N/m:2", lambda x: x <= 0, "zero contact stiffness"),
    ("bag.k_contact", "-100kN/m..100kN/m:3", lambda x: x <= 0, "negative contact stiffness"),
    # A spring stiffness of 0 is allowed (the contact then has no spring): only the negative one is an error row.
    ("bag.k", "-75kN/m..75kN/m:3", lambda x: x < 0, "negative spring stiffness"),
    ("bag.shelf_mass", "-2kg..2kg:3", lambda x: x < 0, "negative shelf mass"),
    ("bag.ratio", "0.5..1.5:3", lambda x: x >= 1, "non-positive upper mass"),
    ("bag.total", "-10kg..10kg:3", lambda x: x <= 0, "non-positive mass"),
]
def _k_rows(rows):
    got = [(float(r["bag.k [N/m]"]), bool((r.get("error") or "").strip())) for r in rows]
    want = [(-75e3, True), (0.0, False), (75e3, False)]
    return got == want or f"rows (bag.k, has error) = {got}, expected {want}: only the negative stiffness is an error row"


GRID_EXTRA = {
    "bag.k.-75kN_m..75kN_m:3": [csv_pred("s.csv", _k_rows, "exactly the negative stiffness is an error row; 0 and 75 kN/m run")],
}
for name, spec, bad, desc in GRID:
    tag = f"{name}.{spec}".replace("*", "").replace("/", "_")
    add(dict(id=f"c1.sweep_vary.{tag}", cat="1", expect="runs" if tag in GRID_EXTRA else "clean", files={"m.stow": DROP},
             cmd=["stow", "sweep", "m.stow", "-q", "--vary", f"{name}={spec}", "-o", "s.csv"],
             checks=[sweep_rows("s.csv", name, bad, desc)] + GRID_EXTRA.get(tag, []),
             why=f"a sweep variant with {desc} is an error row, as `run --set` refuses it"))

SAMPLE = [
    ("bag.c", "normal(0N*s/m, 500N*s/m)", lambda x: x < 0, "negative damping"),
    ("bag.c_contact", "normal(100N*s/m, 1000N*s/m)", lambda x: x < 0, "negative contact damping"),
    ("bag.restitution", "uniform(0.5, 2)", lambda x: x > 1, "restitution above 1"),
    ("bag.restitution", "normal(0, 0.5)", lambda x: x < 0 or x > 1, "restitution outside [0, 1]"),
    ("height", "normal(0m, 0.05m)", lambda x: x < 0, "negative drop height"),
    ("bag.k_contact", "uniform(-100kN/m, 100kN/m)", lambda x: x <= 0, "non-positive contact stiffness"),
    ("bag.k", "normal(0N/m, 75kN/m)", lambda x: x <= 0, "non-positive spring stiffness"),
    ("bag.shelf_mass", "normal(0kg, 2kg)", lambda x: x < 0, "negative shelf mass"),
    ("bag.total", "normal(10kg, 20kg)", lambda x: x <= 0, "non-positive mass"),
]
for name, dist, bad, desc in SAMPLE:
    tag = f"{name}.{dist.split('(')[0]}.{desc.split()[0]}"
    add(dict(id=f"c1.sweep_sample.{tag}", cat="1", expect="clean", files={"m.stow": DROP},
             cmd=["stow", "sweep", "m.stow", "-q", "--sample", f"{name}={dist}", "--samples", "12", "-o", "s.csv"],
             checks=[sweep_rows("s.csv", name, bad, desc)],
             why=f"a Monte Carlo draw with {desc} makes that variant an error row (docs/fit-and-sweep.md)"))

# The whole-sweep --set: same rule as run --set.
add(dict(id="c1.sweep_set.negative_damping", cat="1", expect="refused", files={"m.stow": DROP},
         cmd=["stow", "sweep", "m.stow", "-q", "--set", "bag.c=-350N*s/m", "--vary", "bag.k=50kN/m..100kN/m:2", "-o", "s.csv"],
         checks=[sweep_rows("s.csv", "bag.k", lambda x: True, "every variant has negative damping")],
         why="`--set bag.c=-350N*s/m` is refused by run; sweep should refuse it too"))
add(dict(id="c1.sweep_set.restitution", cat="1", expect="refused", files={"m.stow": DROP},
         cmd=["stow", "sweep", "m.stow", "-q", "--set", "bag.restitution=3", "--vary", "bag.k=50kN/m..100kN/m:2", "-o", "s.csv"],
         why="restitution 3 is refused by run"))

# fit --vary bounds entirely outside the physical range: the fitted value cannot be physical.
FITB = [
    ("bag.c=-1000N*s/m..-10N*s/m", lambda v: v["bag.c"] >= 0, "damping >= 0"),
    ("bag.c_contact=-5000N*s/m..-1N*s/m", lambda v: v["bag.c_contact"] >= 0, "contact damping >= 0"),
    ("bag.restitution=1.5..3", lambda v: 0 <= v["bag.restitution"] <= 1, "restitution in [0, 1]"),
    ("height=-1m..-0.01m", lambda v: v["height"] >= 0, "drop height >= 0"),
    ("bag.k_contact=-1e6N/m..-1N/m", lambda v: v["bag.k_contact"] > 0, "contact stiffness > 0"),
    ("bag.shelf_mass=-5kg..-1kg", lambda v: v["bag.shelf_mass"] >= 0, "shelf mass >= 0"),
]
for spec, ok, desc in FITB:
    add(dict(id=f"c1.fit_bounds.{spec.split('=')[0]}_outside", cat="1", expect="refused", timeout=40,
             files={"m.stow": DROP}, pre=REF, cmd=FIT + ["--vary", spec],
             checks=[fit_values_physical(ok, desc)],
             why=f"bounds that admit only unphysical values are refused ({desc})"))
# Bounds that straddle the limit: the trial points outside must fail (cost 1e6), never run.
for spec, ok, desc in [("bag.c=-1000N*s/m..1000N*s/m", lambda v: v["bag.c"] >= 0, "damping >= 0"),
                       ("bag.restitution=0..3", lambda v: 0 <= v["bag.restitution"] <= 1, "restitution in [0, 1]")]:
    add(dict(id=f"c1.fit_bounds.{spec.split('=')[0]}_straddle", cat="1", expect="clean", timeout=40,
             files={"m.stow": DROP}, pre=[["stow", "run", "m.stow", "-q", "--set", "bag.c=5N*s/m", "--out", "ref"]],
             cmd=FIT + ["--vary", spec],
             checks=[fit_values_physical(ok, desc),
                     pred(lambda r: r.rc != 0 or r.json["failed_evaluations"] > 0 or r.json["parameters"][0]["bounds"][0] >= 0
                          or "bounds reaching outside the physical range were accepted and no trial point failed",
                          "bounds clipped or trial points failing")],
             why="bounds reaching below 0 are refused or clipped to the physical range"))
# fit --fix with unphysical values.
FIX = [
    ("bag.c_contact=-2000N*s/m", "negative contact damping"),
    ("bag.c=-350N*s/m", "negative damping"),
    ("bag.restitution=3", "restitution 3"),
    ("bag.restitution=-1", "restitution -1"),
    ("height=-1m", "a start 1 m below the shelf"),
    ("bag.k_contact=0N/m", "zero contact stiffness"),
    ("bag.k_contact=-5N/m", "negative contact stiffness"),
    ("bag.ratio=0", "a zero mass"),
    ("bag.total=-91kg", "negative mass"),
    ("bag.shelf_mass=-5kg", "negative shelf mass"),
]
for spec, desc in FIX:
    add(dict(id=f"c1.fit_fix.{spec.split('=')[0]}={spec.split('=')[1].replace('*', '').replace('/', '_')}", cat="1",
             expect="refused", timeout=40, files={"m.stow": DROP}, pre=REF,
             cmd=FIT + ["--vary", "bag.k", "--fix", spec], why=f"`--fix` with {desc} is refused, as `--set` is"))
# fit --set with an unphysical value.
add(dict(id="c1.fit_set.negative_damping", cat="1", expect="refused", timeout=40, files={"m.stow": DROP}, pre=REF,
         cmd=FIT + ["--vary", "bag.k", "--set", "bag.c=-1N*s/m"], why="as run --set"))

# Explicit starts below the shelf.
add(dict(id="c1.start.explicit_1m_below", cat="1", expect="clean",
         files={"m.stow": drop_model(start="{ upper = -1 m, lower = -1 m }")},
         cmd=["stow", "run", "m.stow"], checks=[refused_or_warned("a start 1 m below the shelf (531 kN in the contact at t = 0)")],
         why="a start below the shelf is refused, or at least warned about"))
add(dict(id="c1.start.single_particle_below", cat="1", expect="clean",
         files={"m.stow": one_dof(start="{ p = -1 m }")},
         cmd=["stow", "run", "m.stow"], checks=[refused_or_warned("particle 1 m inside the shelf")]))
add(dict(id="c1.start.array_below", cat="1", expect="clean",
         files={"m.stow": """use cargo.particle_column
vehicle ground { motion = stationary }
mount box on ground { at = (0, 0, 0) m }
cargo col = particle_column(n = 3) in box { start = { p = (-1, -0.5, 0) m } }
output f = col.force
simulate { until = 0.2 s }
"""}, cmd=["stow", "run", "m.stow"], checks=[refused_or_warned("column start below the shelf")]))
add(dict(id="c1.start.below_via_set", cat="1", expect="clean",
         files={"m.stow": """use cargo.sand_bag
param h = 10 mm
vehicle ground { motion = stationary }
mount box on ground { at = (0, 0, 0) m }
cargo bag = sand_bag() in box { start = { upper = h, lower = h } }
output f = bag.force
simulate { until = 0.2 s }
"""}, cmd=["stow", "run", "m.stow", "--set", "h=-2m"], checks=[refused_or_warned("start 2 m below via --set")]))
add(dict(id="c1.start.upper_below_lower", cat="1", expect="clean",
         files={"m.stow": drop_model(start="{ upper = 0 m, lower = 0.5 m }")},
         cmd=["stow", "run", "m.stow", "--json"], checks=[finite_json()]))

# Safety factors.
tri = triangle_csv()
for sf, want in [("0.5", "refused"), ("0.5 .. 2", "refused"), ("1 .. 0.5", "refused"), ("0.99", "refused"),
                 ("0", "refused"), ("-1", "refused"), ("-1.5 .. -1.3", "refused")]:
    add(dict(id=f"c1.safety.{sf.replace(' ', '')}", cat="1", expect=want,
             files={"tri.csv": tri, "m.stow": tri_fatigue_model(extra=f"safety = {sf}")},
             cmd=["stow", "fatigue", "m.stow"], why="a safety factor below 1 makes the life longer: it is refused"))
add(dict(id="c1.safety.reversed_range", cat="1", expect="refused", status=1,
         files={"tri.csv": tri, "m.stow": tri_fatigue_model(extra="safety = 1.5 .. 1.3")},
         cmd=["stow", "fatigue", "m.stow", "--json"],
         checks=[stderr_has(r"E0414", "is E0414"), stderr_has(r"revers", "says the range is reversed")],
         why="a reversed range of safety factors `1.5 .. 1.3` is refused (E0414, exit 1)"))
add(dict(id="c1.safety.via_param_set", cat="1", expect="refused",
         files={"tri.csv": tri, "m.stow": tri_fatigue_model(extra="safety = sf").replace("simulate", "param sf = 1.3\nsimulate")},
         cmd=["stow", "fatigue", "m.stow", "--set", "sf=0.2"], why="safety 0.2 via --set is refused"))
add(dict(id="c1.safety.sweep_sample", cat="1", expect="clean",
         files={"tri.csv": tri, "m.stow": tri_fatigue_model(extra="safety = sf").replace("simulate", "param sf = 1.3\nsimulate")},
         cmd=["stow", "sweep", "m.stow", "-q", "--vary", "sf=-1..2:4", "-o", "s.csv"],
         checks=[sweep_rows("s.csv", "sf", lambda x: x < 1, "safety below 1")]))

# Other physical quantities through parameters.
GP = """use cargo.sand_bag
param g = 9.81 m/s^2
vehicle ground { motion = stationary(g = g) }
mount box on ground { at = (0, 0, 0) m }
cargo bag = sand_bag() in box { start = drop(10 mm) }
output f = bag.force
simulate { until = 0.3 s }
"""
add(dict(id="c1.gravity.negative_set", cat="1", expect="refused", files={"m.stow": GP},
         cmd=["stow", "run", "m.stow", "--set", "g=-9.81m/s^2"], why="gravity must not be negative (E0402)"))
add(dict(id="c1.gravity.negative_sweep", cat="1", expect="clean", files={"m.stow": GP},
         cmd=["stow", "sweep", "m.stow", "-q", "--vary", "g=-9.81m/s^2..9.81m/s^2:3", "-o", "s.csv"],
         checks=[sweep_rows("s.csv", "g", lambda x: x < 0, "negative gravity")]))
FLEX = """use cargo.sand_bag
param ms = 12.6 kg
param ks = 5 MN/m
param cs = 500 N*s/m
vehicle ground { motion = stationary }
mount box on ground { at = (0, 0, 0) m; shelf = flexible(mass = ms, stiffness = ks, damping = cs) }
cargo bag = sand_bag() in box { start = drop(10 mm) }
output f = bag.force
simulate { until = 0.3 s }
"""
for nm, val, bad in [("ms", "-1kg", lambda x: x <= 0), ("ks", "0N/m", lambda x: x <= 0), ("cs", "-10N*s/m", lambda x: x < 0)]:
    add(dict(id=f"c1.flexible_shelf.set_{nm}", cat="1", expect="refused", files={"m.stow": FLEX},
             cmd=["stow", "run", "m.stow", "--set", f"{nm}={val}"], why="flexible shelf mass/stiffness positive, damping >= 0"))
    lo = {"ms": "-1kg..1kg:3", "ks": "-1MN/m..1MN/m:3", "cs": "-100N*s/m..100N*s/m:3"}[nm]
    add(dict(id=f"c1.flexible_shelf.sweep_{nm}", cat="1", expect="clean", files={"m.stow": FLEX},
             cmd=["stow", "sweep", "m.stow", "-q", "--vary", f"{nm}={lo}", "-o", "s.csv"],
             checks=[sweep_rows("s.csv", nm, bad, f"unphysical flexible shelf {nm}")]))
COURSE = """use cargo.sand_bag
param v = 21 mph
param len = 20 m
vehicle truck { motion = course(class = E, speed = v, length = len) }
mount box on truck { at = (0, 0, 0) m }
cargo bag = sand_bag() in box
output f = bag.force
simulate { until = end }
"""
add(dict(id="c1.course.negative_speed_set", cat="1", expect="refused", files={"m.stow": COURSE},
         cmd=["stow", "run", "m.stow", "--set", "v=-21mph"], why="a course speed must be positive"))
add(dict(id="c1.course.negative_length_sweep", cat="1", expect="clean", files={"m.stow": COURSE},
         cmd=["stow", "sweep", "m.stow", "-q", "--vary", "len=-20m..20m:3", "-o", "s.csv"],
         checks=[sweep_rows("s.csv", "len", lambda x: x <= 0, "non-positive course length")]))
# Fatigue methods with unphysical constants.
for meth in ["stress_life(s_d = -20 MPa, n_d = 1e6, k = 5)", "stress_life(s_d = 20 MPa, n_d = 0, k = 5)",
             "stress_life(s_d = 20 MPa, n_d = 1e6, k = -5)", "stress_life(s_d = 20 MPa, n_d = 1e6, k = 5, k2 = -1)",
             "pseudo_damage(m = -5)", "pseudo_damage(m = 0)"]:
    add(dict(id=f"c1.fatigue_method.{meth.replace(' ', '')[:60]}", cat="1", expect="refused",
             files={"tri.csv": tri, "m.stow": tri_fatigue_model(method=meth)},
             cmd=["stow", "fatigue", "m.stow"], why="fatigue constants must be positive"))
for rep in ("0", "-3"):
    add(dict(id=f"c1.fatigue_repeats.{rep}", cat="1", expect="refused",
             files={"tri.csv": tri, "m.stow": tri_fatigue_model(extra=f"repeats = {rep}")},
             cmd=["stow", "fatigue", "m.stow"]))
add(dict(id="c1.fatigue_repeats.sweep_negative", cat="1", expect="clean",
         files={"tri.csv": tri, "m.stow": tri_fatigue_model(extra="repeats = rp").replace("simulate", "param rp = 10\nsimulate")},
         cmd=["stow", "sweep", "m.stow", "-q", "--vary", "rp=-10..10:3", "-o", "s.csv"],
         checks=[sweep_rows("s.csv", "rp", lambda x: x <= 0, "non-positive repeats")]))
# Materials.
for mat in ["steel_uml(uts = 0 MPa)", "steel_uml(uts = -300 MPa)", "steel_uml(uts = 300 MPa, e = 0 GPa)",
            "steel_uml(uts = 300 MPa, e = -210 GPa)", "aluminium_uml(uts = -1 MPa)"]:
    add(dict(id=f"c1.material.{mat.replace(' ', '')}", cat="1", expect="refused", files={},
             cmd=["stow", "material", mat], why="material constants must be positive"))
add(dict(id="c1.material.uts_sweep_negative", cat="1", expect="clean",
         files={"tri.csv": tri, "m.stow": tri_fatigue_model(method="strain_life", material="material = steel_uml(uts = u)").replace(
             "simulate", "param u = 300 MPa\nsimulate")},
         cmd=["stow", "sweep", "m.stow", "-q", "--vary", "u=-300MPa..300MPa:3", "-o", "s.csv"],
         checks=[sweep_rows("s.csv", "u", lambda x: x <= 0, "non-positive ultimate strength")]))
