"""Category 0: well-posed inputs with an independent truth (closed form or a reference
implementation), so that a wrong answer with exit status 0 is caught, not only crashes."""

import json
import math
import random

from lib import *  # noqa: F403

CASES = []
add = CASES.append

# --- Free fall: the first touchdown of a drop from h is at sqrt(2h/g). -----------------------
for h_mm, g in [(10, 9.81), (25, 9.81), (50, 9.81), (80, 9.81), (200, 9.81), (1000, 9.81), (50, 9.80665),
                (50, 3.71), (50, 24.79), (0.5, 9.81)]:
    add(dict(
        id=f"base.drop.touchdown.h{h_mm}mm.g{g}", cat="0", expect="runs",
        files={"m.stow": drop_model(h=f"{h_mm} mm", g=f"{g} m/s^2", sim="until = 1.5 s; sample = 10 kHz; rtol = 1e-8")},
        cmd=["stow", "run", "m.stow", "--json"],
        checks=[json_close("events.first_touchdown", t_touchdown(h_mm / 1000, g), rel=1e-6)],
        why=f"first touchdown at sqrt(2h/g) = {t_touchdown(h_mm / 1000, g):.9f} s",
    ))

# --set of the height gives the same physics as writing it.
for h_mm in (30, 120):
    add(dict(
        id=f"base.drop.set_height.{h_mm}mm", cat="0", expect="runs",
        files={"m.stow": drop_model()},
        cmd=["stow", "run", "m.stow", "--json", "--set", f"height={h_mm}mm"],
        checks=[json_close("events.first_touchdown", t_touchdown(h_mm / 1000), rel=1e-6)],
    ))

# Interpreter and JIT agree with the truth too.
add(dict(
    id="base.drop.interp", cat="0", expect="runs",
    files={"m.stow": drop_model()},
    cmd=["stow", "run", "m.stow", "--json", "--backend", "interp"],
    checks=[json_close("events.first_touchdown", t_touchdown(0.05), rel=1e-6),
            # The peak of the continuous solution (between samples), as the JIT, `run` and a
            # one-point sweep report it.
            json_close("outputs.contact.max", 3865.6028322020675, rel=1e-9)],
))
add(dict(
    id="base.drop.jit_equals_interp", cat="0", expect="runs",
    files={"m.stow": drop_model()},
    pre=[["stow", "run", "m.stow", "-q", "--backend", "interp", "--out", "a"]],
    cmd=["stow", "run", "m.stow", "-q", "--out", "b"],
    checks=[pred(lambda r: r.text("a/timeseries.csv") == r.text("b/timeseries.csv")
                 and r.text("a/events.csv") == r.text("b/events.csv"), "JIT and interpreter write the same bytes")],
))

# --- The settled bag: (91 + 1.4) kg * 9.81 m/s^2 = 906.444 N. ---------------------------------
add(dict(
    id="base.settled.bag_weight", cat="0", expect="runs",
    files={"m.stow": settled_model()},
    cmd=["stow", "run", "m.stow", "--json"],
    checks=[json_close("outputs.contact.max", SETTLED_BAG, rel=1e-6),
            json_close("outputs.contact.min", SETTLED_BAG, rel=1e-6),
            json_close("outputs.gload.mean", 9.81 / 9.80665, rel=1e-9)],
    why="the settled contact force is the weight of bag and shelf mass, 906.444 N",
))
for total, g in [(50, 9.81), (200, 9.81), (91, 1.62), (91, 9.80665)]:
    want = (total + 1.4) * g
    add(dict(
        id=f"base.settled.total{total}kg.g{g}", cat="0", expect="runs",
        files={"m.stow": settled_model(g=f"{g} m/s^2")},
        cmd=["stow", "run", "m.stow", "--json", "--set", f"bag.total={total}kg"],
        checks=[json_close("outputs.contact.mean", want, rel=1e-6)],
        why=f"settled force (total + 1.4 kg) g = {want:.4f} N",
    ))
# A tilted shelf feels g cos(45 deg).
add(dict(
    id="base.settled.tilted45", cat="0", expect="runs",
    files={"m.stow": settled_model(normal="(0, 1, 1)")},
    cmd=["stow", "run", "m.stow", "--json"],
    checks=[json_close("outputs.contact.mean", SETTLED_BAG / math.sqrt(2), rel=1e-6),
            json_close("outputs.gload.mean", 9.81 / math.sqrt(2) / 9.80665, rel=1e-9)],
))
# The drop test settles to the weight at the end.
add(dict(
    id="base.drop.settles_to_weight", cat="0", expect="runs",
    files={"m.stow": drop_model(sim="until = 3 s; sample = 1 kHz; rtol = 1e-8")},
    cmd=["stow", "run", "m.stow", "-q", "--out", "o"],
    checks=[csv_pred("o/timeseries.csv", lambda rows: abs(float(rows[-1]["contact [N]"]) - SETTLED_BAG) < 0.005 * SETTLED_BAG
                     or f"last contact {rows[-1]['contact [N]']} N, expected {SETTLED_BAG:.2f}", "settles to 906.4 N")],
))
# The shipped drop test: touchdown, the plastic impact's velocity jump m/(m + m_s).
add(dict(
    id="base.drop.impact_velocity_jump", cat="0", expect="runs",
    files={"m.stow": drop_model()},
    cmd=["stow", "run", "m.stow", "-q", "--out", "o"],
    checks=[csv_pred("o/events.csv", lambda rows: (
        abs(float(rows[0]["velocity_before [m/s]"]) + math.sqrt(2 * 9.81 * 0.05)) < 1e-6
        and abs(float(rows[0]["velocity_after [m/s]"]) / float(rows[0]["velocity_before [m/s]"]) - 36.4 / 37.8) < 1e-9)
        or f"first event {rows[0]}", "v- = -sqrt(2gh), v+/v- = m/(m + m_s)")],
))

# --- One degree of freedom on an undamped linear contact: F_max = mg + sqrt((mg)^2 + 2mghk). ---
for m, k, h in [(1, 1e5, 0.05), (2, 5e5, 0.01), (10, 1e6, 0.1), (0.1, 1e4, 0.2)]:
    want = drop_peak_linear(m, k, h)
    add(dict(
        id=f"base.onedof.peak.m{m}.k{k:g}.h{h}", cat="0", expect="runs",
        files={"m.stow": one_dof(m=f"{m} kg", k=f"{k} N/m", start=f"drop({h} m)",
                                 sim="until = 0.3 s; sample = 100 kHz; rtol = 1e-10; atol = 1e-12")},
        cmd=["stow", "run", "m.stow", "--json"],
        checks=[json_close("outputs.force.max", want, rel=2e-4)],
        why=f"peak force of a mass dropped on a spring: {want:.4f} N",
    ))
# Settled 1-DOF: q = -mg/k.
add(dict(
    id="base.onedof.settled_deflection", cat="0", expect="runs",
    files={"m.stow": one_dof(m="2 kg", k="100 kN/m", start="settled", sim="until = 0.1 s")},
    cmd=["stow", "run", "m.stow", "--json"],
    checks=[json_close("outputs.q.mean", -2 * 9.81 / 1e5, rel=1e-9), json_close("outputs.force.mean", 2 * 9.81, rel=1e-9)],
))

# --- Restitution: a light ball on a heavy shelf bounces with e' = (e m_s - m)/(m + m_s). ------
for e in (0.5, 0.8):
    m, ms, h, g = 0.001, 100.0, 0.01, 9.80665
    t1 = math.sqrt(2 * h / g)
    ep = (e * ms - m) / (m + ms)
    t2 = t1 + 2 * ep * g * t1 / g
    model = f"""model ball() {{
    particle p {{ mass = 1 g }}
    contact floor: p on shelf {{ stiffness = 1e9 N/m; shelf_mass = 100 kg; restitution = {e} }}
    output q = p.q
}}
vehicle ground {{ motion = stationary }}
mount box on ground {{ at = (0, 0, 0) m }}
cargo b = ball() in box {{ start = drop(10 mm) }}
output q = b.q
simulate {{ until = 0.2 s; rtol = 1e-10; atol = 1e-13 }}
"""
    add(dict(
        id=f"base.bounce.second_touchdown.e{e}", cat="0", expect="runs",
        files={"m.stow": model},
        cmd=["stow", "run", "m.stow", "-q", "--out", "o"],
        checks=[csv_pred("o/events.csv", lambda rows, t2=t2: (
            abs(float([x for x in rows if x["kind"] == "touchdown"][1]["t [s]"]) - t2) < 1e-5)
            or f"second touchdown at {[x for x in rows if x['kind'] == 'touchdown'][1]['t [s]']}, expected {t2:.7f}",
            f"second touchdown at {t2:.6f} s")],
    ))
# e = 1 on a heavy shelf: bounces for ever, period 2 sqrt(2h/g): 11 touchdowns in 1 s.
add(dict(
    id="base.bounce.elastic_count", cat="0", expect="runs",
    files={"m.stow": """model ball() {
    particle p { mass = 1 g }
    contact floor: p on shelf { stiffness = 1e12 N/m; shelf_mass = 100 kg; restitution = 1 }
}
vehicle ground { motion = stationary }
mount box on ground { at = (0, 0, 0) m }
cargo b = ball() in box { start = drop(10 mm) }
simulate { until = 1 s }
"""},
    cmd=["stow", "run", "m.stow", "--json"],
    checks=[json_pred("events.count['b.floor.touchdown']", lambda n: n == 11, "11 touchdowns")],
))

# --- Mount transform on a rotating hull (canonical table, constant rates). --------------------
# omega = (0, 0, 2) rad/s, r_P = (1, 0, 0) m: centripetal specific force (-4, 0, 0) m/s^2.
w_table = constant_csv(fz=9.80665, w=(0, 0, 2))
for normal, want in [("(0, 0, 1)", 1.0), ("(1, 0, 0)", -4 / 9.80665), ("(1, 0, 1)", (9.80665 - 4) / math.sqrt(2) / 9.80665),
                     ("(-1, 0, 0)", 4 / 9.80665)]:
    add(dict(
        id=f"base.mount.centripetal.{normal.replace(' ', '')}", cat="0", expect="runs",
        files={"w.csv": w_table, "m.stow": table_model('table("w.csv")', at="(1, 0, 0) m", normal=normal, start="drop(1 m)")},
        cmd=["stow", "run", "m.stow", "--json"],
        checks=[json_close("outputs.gload.mean", want, rel=1e-9, abs_=1e-12)],
        why=f"g-load = c3 . (f + w x (w x r)) / g_n = {want:.6f}",
    ))
# alpha = (0, 0, 3) rad/s^2 at r_P = (1, 0, 0): alpha x r = (0, 3, 0).
add(dict(
    id="base.mount.angular_acceleration", cat="0", expect="runs",
    files={"a.csv": constant_csv(fz=9.80665, alpha=(0, 0, 3)),
           "m.stow": table_model('table("a.csv")', at="(1, 0, 0) m", normal="(0, 1, 0)", start="drop(1 m)")},
    cmd=["stow", "run", "m.stow", "--json"],
    checks=[json_close("outputs.gload.mean", 3 / 9.80665, rel=1e-9)],
))
# IMU log: the offset from the IMU to the centre of mass is applied (omega x (omega x offset)).
add(dict(
    id="base.imu.offset_applied", cat="0", expect="runs",
    files={"i.csv": "time,wx,wy,wz,ax,ay,az\n" + "".join(f"{i / 10},2,0,0,0,0,9.80665\n" for i in range(11)),
           "m.stow": table_model('table("i.csv", format = imu, offset = (0, 0, 1) m)', start="drop(1 m)")},
    cmd=["stow", "run", "m.stow", "--json"],
    checks=[json_close("outputs.gload.mean", 1 - 4 / 9.80665, rel=1e-6)],
))
# IMU log in g and deg/s with `units`.
add(dict(
    id="base.imu.units_gn", cat="0", expect="runs",
    files={"i.csv": "time,wx,wy,wz,ax,ay,az\n" + "".join(f"{i / 10},0,0,0,0,0,1\n" for i in range(11)),
           "m.stow": table_model('table("i.csv", format = imu, units = { ax = gn, ay = gn, az = gn })', start="drop(1 m)")},
    cmd=["stow", "run", "m.stow", "--json"],
    checks=[json_close("outputs.gload.mean", 1.0, rel=1e-9)],
))
add(dict(
    id="base.imu.columns_renamed", cat="0", expect="runs",
    files={"i.csv": "stamp,gx,gy,gz,accx,accy,accz\n" + "".join(f"{i / 10},0,0,0,0,0,9.80665\n" for i in range(11)),
           "m.stow": table_model('table("i.csv", format = imu, columns = { time = "stamp", wx = "gx", wy = "gy", wz = "gz", ax = "accx", ay = "accy", az = "accz" })', start="drop(1 m)")},
    cmd=["stow", "run", "m.stow", "--json"],
    checks=[json_close("outputs.gload.mean", 1.0, rel=1e-9)],
))
# A table window and repetitions give the run's length.
add(dict(
    id="base.table.window_length", cat="0", expect="runs",
    files={"w.csv": constant_csv(), "m.stow": table_model('table("w.csv", from = 0.2 s, to = 0.7 s)')},
    cmd=["stow", "run", "m.stow", "--json"],
    checks=[json_close("t_end", 0.5, rel=1e-9)],
))

# --- Fatigue with a closed form: a triangle wave of stress amplitude Sa, 10 cycles. -----------
Sa = 100e6 * 5 / 9.80665
tri = triangle_csv()
for s_d, k, n_d, rep in [(20e6, 5, 1e6, 1), (20e6, 5, 1e6, 100), (30e6, 3, 2e6, 1), (10e6, 7, 1e7, 7)]:
    D = rep * 10 * (Sa / s_d) ** k / n_d
    add(dict(
        id=f"base.fatigue.stress_life.sd{s_d / 1e6:g}.k{k}.rep{rep}", cat="0", expect="runs",
        files={"tri.csv": tri, "m.stow": tri_fatigue_model(
            method=f"stress_life(s_d = {s_d / 1e6:g} MPa, n_d = {n_d:g}, k = {k})", extra=f"repeats = {rep}")},
        cmd=["stow", "fatigue", "m.stow", "--json"],
        checks=[json_close("fatigue.f.cases.f.damage", D, rel=1e-9), json_close("fatigue.f.cases.f.cycles", 10, rel=0)],
        why=f"Basquin: D = n (Sa/s_d)^k / n_d = {D:.6g}",
    ))
# Below the endurance amplitude with a cut-off: no damage; with a second slope k2: damage.
add(dict(
    id="base.fatigue.stress_life.below_cutoff", cat="0", expect="runs",
    files={"tri.csv": tri, "m.stow": tri_fatigue_model(method="stress_life(s_d = 60 MPa, n_d = 1e6, k = 5)")},
    cmd=["stow", "fatigue", "m.stow", "--json"],
    checks=[json_close("fatigue.f.cases.f.damage", 0.0, abs_=0)],
))
add(dict(
    id="base.fatigue.stress_life.k2", cat="0", expect="runs",
    files={"tri.csv": tri, "m.stow": tri_fatigue_model(method="stress_life(s_d = 60 MPa, n_d = 1e6, k = 5, k2 = 9)")},
    cmd=["stow", "fatigue", "m.stow", "--json"],
    checks=[json_close("fatigue.f.cases.f.damage", 10 * (Sa / 60e6) ** 9 / 1e6, rel=1e-9)],
))
add(dict(
    id="base.fatigue.pseudo_damage", cat="0", expect="runs",
    files={"tri.csv": tri, "m.stow": tri_fatigue_model(method="pseudo_damage(m = 3)")},
    cmd=["stow", "fatigue", "m.stow", "--json"],
    checks=[json_close("fatigue.f.cases.f.damage", 10 * (2 * Sa) ** 3, rel=1e-9)],
))
# Safety factor: life / 1.5 .. life / 1.3.
add(dict(
    id="base.fatigue.safety_range", cat="0", expect="runs",
    files={"tri.csv": tri, "m.stow": tri_fatigue_model(extra="safety = 1.3 .. 1.5")},
    cmd=["stow", "fatigue", "m.stow", "--json"],
    checks=[pred(lambda r: (lambda c: abs(c["life_safety"][0] - c["life"] / 1.5) < 1e-9 * c["life"]
                            and abs(c["life_safety"][1] - c["life"] / 1.3) < 1e-9 * c["life"])(r.json["fatigue"]["f"]["cases"]["f"]),
                 "life with safety = life/1.5 .. life/1.3")],
))
# The shipped box: the documented figures.
add(dict(
    id="base.fatigue.stowage_box_documented", cat="0", expect="runs",
    files={},
    cmd=["stow", "fatigue", "{models}/stowage_box.stow", "--json"],
    # Default residue (= repeat, as repeats > 1): 0.273005 and 2.31955 per duty cycle (models/stowage_box.stow,
    # docs/language.md).
    checks=[json_close("fatigue.bolt_hole.cases.quasi_static.damage", 0.273005, rel=1e-4),
            json_close("fatigue.bolt_hole.cases.particle.damage", 2.31955, rel=1e-4)],
))
# The same box with `residue = half`: 0.266467 and 1.96935.
_box = (MODELS / "stowage_box.stow").read_text()
_box = _box.replace('table("data/', f'table("{MODELS}/data/').replace("    repeats  = 2682", "    residue  = half\n    repeats  = 2682", 1)
add(dict(
    id="base.fatigue.stowage_box_documented.residue_half", cat="0", expect="runs",
    files={"m.stow": _box},
    cmd=["stow", "fatigue", "m.stow", "--json"],
    checks=[pred(lambda r: "residue  = half" in r.text("m.stow"), "the copy of the box sets `residue = half`"),
            json_close("fatigue.bolt_hole.cases.quasi_static.damage", 0.266467, rel=1e-4),
            json_close("fatigue.bolt_hole.cases.particle.damage", 1.96935, rel=1e-4)],
))

# --- Strain-life: Coffin-Manson and SWT lives against bisection. ------------------------------
for name, mat, props in [("steel300", "steel_uml(uts = 300 MPa)", steel_uml(300e6)),
                         ("steel800", "steel_uml(uts = 800 MPa)", steel_uml(800e6)),
                         ("steel1200", "steel_uml(uts = 1200 MPa)", steel_uml(1200e6)),
                         ("alu300", "aluminium_uml(uts = 300 MPa)", alu_uml(300e6))]:
    head = "materials.aluminium_uml" if "alu" in name else "materials.steel_uml"
    for eps in (0.001, 0.002, 0.005, 0.01):
        N = coffin_manson_life(eps, **props)
        add(dict(
            id=f"base.material.strain_life.{name}.eps{eps}", cat="0", expect="runs",
            files={}, cmd=["stow", "material", mat, f"--strain-amplitude={eps}", "--json"],
            checks=[json_pred("life_at_strain_amplitude",
                              lambda x, N=N: x is None and N > 5e5 or (isinstance(x, float) and abs(x - N) < 1e-6 * N),
                              f"N = {N:.6g} cycles")],
        ))
    for swt in (1e6, 2e6):
        N = swt_life(swt, **props)
        add(dict(
            id=f"base.material.swt.{name}.{swt / 1e6:g}MPa", cat="0", expect="runs",
            files={}, cmd=["stow", "material", mat, f"--swt={swt / 1e6:g}MPa", "--json"],
            checks=[json_pred("life_at_swt", lambda x, N=N: isinstance(x, float) and abs(x - N) < 1e-6 * N,
                              f"N = {N:.6g} cycles")],
        ))

# --- Rainflow against a reference implementation. ---------------------------------------------
astm = [-2, 1, -3, 5, -1, 3, -4, 4, -2]


def rf_check(series):
    ref = rainflow_astm(series)
    count = sum(n for _, n in ref)
    pd5 = sum(n * rng ** 5 for rng, n in ref)

    def f(r):
        tot = r.json["total"]
        if abs(tot["count"] - count) > 1e-9 or abs(tot["pseudo_damage_m5"] - pd5) > 1e-9 * max(1, pd5):
            return f"count {tot['count']}, Σn·ΔS^5 {tot['pseudo_damage_m5']}; the reference: {count}, {pd5}"
        got = sorted((round(c[0], 9), c[2]) for c in r.json["cycles"])
        want = sorted((round(a, 9), b) for a, b in ref)
        if got != want:
            return f"cycles {got[:8]} != reference {want[:8]}"
    return Check(f, "rainflow = ASTM reference", "wrong-exit-0", only_on_success=True)


def series_csv(xs, name="x"):
    return f"t,{name}\n" + "".join(f"{i},{x!r}\n" for i, x in enumerate(xs))


add(dict(id="base.rainflow.astm_example", cat="0", expect="runs", files={"s.csv": series_csv(astm)},
         cmd=["stow", "rainflow", "s.csv", "--column", "x", "--json"], checks=[rf_check(astm)]))
rnd = random.Random(7)
for i in range(8):
    xs = [round(rnd.uniform(-100, 100), 3) for _ in range(rnd.randint(5, 400))]
    add(dict(id=f"base.rainflow.random{i}", cat="0", expect="runs", files={"s.csv": series_csv(xs)},
             cmd=["stow", "rainflow", "s.csv", "--column", "x", "--json"], checks=[rf_check(xs)]))
add(dict(id="base.rainflow.repeat_residue", cat="0", expect="runs", files={"s.csv": series_csv(astm)},
         cmd=["stow", "rainflow", "s.csv", "--column", "x", "--json", "--residue", "repeat"],
         checks=[pred(lambda r: sorted((c[0], c[2]) for c in r.json["cycles"]) == [(3.0, 1.0), (4.0, 1.0), (7.0, 1.0), (9.0, 1.0)],
                      "ASTM 5.4.5 on the example: full cycles 3, 4, 7, 9")]))
add(dict(id="base.rainflow.hysteresis_drops_all", cat="0", expect="runs", files={"s.csv": series_csv(astm)},
         cmd=["stow", "rainflow", "s.csv", "--column", "x", "--json", "--hysteresis", "100"],
         checks=[json_pred("cycles", lambda c: c == [], "no cycle larger than 100")]))

# --- Sweeps, merge, reliability. ----------------------------------------------------------------
add(dict(
    id="base.sweep.grid_values", cat="0", expect="runs",
    files={"m.stow": drop_model()},
    cmd=["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=100N*s/m..500N*s/m:5", "--vary", "height=10mm..50mm:3", "-o", "s.csv"],
    checks=[csv_pred("s.csv", lambda rows: len(rows) == 15 and all(
        abs(float(r["bag.c [N*s/m]"]) - (100 + 100 * (i // 3))) < 1e-9 and abs(float(r["height [m]"]) - (0.01 + 0.02 * (i % 3))) < 1e-12
        and int(r["variant"]) == i for i, r in enumerate(rows)), "cartesian grid, first axis slowest")],
))
add(dict(
    id="base.sweep.grid_touchdown_matches_run", cat="0", expect="runs",
    files={"m.stow": drop_model(), },
    cmd=["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=350N*s/m..350N*s/m:1", "-o", "s.csv"],
    cmd2=["stow", "run", "m.stow", "--json"],
    checks=[csv_pred("s.csv", lambda rows: len(rows) == 1 and abs(float(rows[0]["contact.max [N]"]) - 3865.6028322020675) <= 1e-9 * 3865.6028322020675,
                     "a one-point sweep gives the run's peak of the continuous solution, 3865.6028322020675 N"),
            pred(lambda r: (lambda a, b: abs(a - b) <= 1e-12 * abs(b) or f"sweep contact.max = {a!r}, `run --json` outputs.contact.max = {b!r}")(
                     float(r.csv("s.csv")[0]["contact.max [N]"]), r.other.json["outputs"]["contact"]["max"]),
                 "the sweep's contact.max equals `stow run --json`'s outputs.contact.max")],
))
add(dict(
    id="base.sweep.mc_uniform_in_range", cat="0", expect="runs",
    files={"m.stow": drop_model()},
    cmd=["stow", "sweep", "m.stow", "-q", "--sample", "bag.c=uniform(100N*s/m, 500N*s/m)", "--samples", "40", "-o", "s.csv"],
    checks=[csv_pred("s.csv", lambda rows: len(rows) == 40 and all(100 <= float(r["bag.c [N*s/m]"]) <= 500 for r in rows),
                     "40 draws inside [100, 500]")],
))
add(dict(
    id="base.sweep.jobs_independent", cat="0", expect="runs",
    files={"m.stow": drop_model()},
    pre=[["stow", "sweep", "m.stow", "-q", "--sample", "bag.c=normal(350N*s/m, 30N*s/m)", "--samples", "12", "--jobs", "1", "-o", "a.csv"]],
    cmd=["stow", "sweep", "m.stow", "-q", "--sample", "bag.c=normal(350N*s/m, 30N*s/m)", "--samples", "12", "--jobs", "2", "-o", "b.csv"],
    checks=[pred(lambda r: r.text("a.csv") == r.text("b.csv"), "the same bytes for 1 and 2 jobs")],
))
add(dict(
    id="base.sweep.seed_changes_draws", cat="0", expect="runs",
    files={"m.stow": drop_model()},
    pre=[["stow", "sweep", "m.stow", "-q", "--sample", "bag.c=normal(350N*s/m, 30N*s/m)", "--samples", "3", "--seed", "1", "-o", "a.csv"]],
    cmd=["stow", "sweep", "m.stow", "-q", "--sample", "bag.c=normal(350N*s/m, 30N*s/m)", "--samples", "3", "--seed", "2", "-o", "b.csv"],
    checks=[pred(lambda r: r.text("a.csv") != r.text("b.csv"), "another seed, other draws")],
))
add(dict(
    id="base.merge.roundtrip", cat="0", expect="runs",
    files={"m.stow": drop_model()},
    pre=[["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=100N*s/m..500N*s/m:7", "-o", "all.csv"]]
    + [["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=100N*s/m..500N*s/m:7", "--shard", f"{i}/3", "-o", f"p{i}.csv"] for i in (1, 2, 3)],
    cmd=["stow", "merge", "p3.csv", "p1.csv", "p2.csv", "-o", "m.csv", "-q"],
    checks=[pred(lambda r: r.text("m.csv") == r.text("all.csv"), "merged = unsharded, byte for byte")],
))
add(dict(
    id="base.sweep.wilson_zero_failures", cat="0", expect="runs",
    files={"tri.csv": tri, "m.stow": tri_fatigue_model()},
    cmd=["stow", "sweep", "m.stow", "--vary", "bag.c=100N*s/m..500N*s/m:9", "-o", "s.csv", "--json"],
    checks=[json_close("reliability[0].interval[1]", wilson_upper_zero(9), rel=1e-9)],
))
# Fit recovers a damping from a reference made with it.
add(dict(
    id="base.fit.recovers_damping", cat="0", expect="runs", timeout=60,
    files={"m.stow": drop_model()},
    pre=[["stow", "run", "m.stow", "-q", "--set", "bag.c=500N*s/m", "--out", "ref"]],
    cmd=["stow", "fit", "m.stow", "--reference", "ref/timeseries.csv", "--column", "contact", "--vary", "bag.c",
         "--max-evaluations", "200", "--json"],
    checks=[pred(lambda r: abs(r.json["parameters"][0]["value"] - 500) < 10 or r.json["parameters"][0], "c = 500 N*s/m within 2 %")],
))
add(dict(
    id="base.fit.reference_in_kN", cat="0", expect="runs", timeout=60,
    files={"m.stow": drop_model()},
    pre=[["stow", "run", "m.stow", "-q", "--out", "ref"]],
    cmd=["python3", "-c", "import csv,subprocess,sys;r=list(csv.reader(open('ref/timeseries.csv')));"
         "open('k.csv','w').write('t [s],contact [kN]\\n'+''.join(f'{a},{float(b)/1000!r}\\n' for a,b in r[1:]));"
         "sys.exit(subprocess.call(['{stow}','fit','m.stow','--reference','k.csv','--column','contact','--vary','bag.c','--max-evaluations','10','--json']))"],
    checks=[json_pred("relative_rms", lambda x: x < 1e-9, "the reference in kN matches the model in N")],
))

# --- Course: deterministic, the documented sample count. ---------------------------------------
add(dict(
    id="base.course.deterministic", cat="0", expect="runs",
    files={}, pre=[["stow", "course", "--class", "E", "--speed", "21mph", "--length", "50m", "-q", "-o", "a.csv"]],
    cmd=["stow", "course", "--class", "E", "--speed", "21mph", "--length", "50m", "-q", "-o", "b.csv"],
    checks=[pred(lambda r: r.text("a.csv") == r.text("b.csv"), "same seed, same bytes")],
))
add(dict(
    id="base.course.shipped_reproduced", cat="0", expect="runs", timeout=60,
    files={}, cmd=["stow", "course", "--class", "E", "--speed", "21mph", "--length", "300m", "--seed", "1", "-q", "-o", "c.csv"],
    checks=[pred(lambda r: r.text("c.csv") == (MODELS / "data/course_e_21mph.csv").read_text(), "the shipped course, byte for byte")],
))
add(dict(
    id="base.course.sample_rate", cat="0", expect="runs",
    files={}, cmd=["stow", "course", "--class", "C", "--speed", "10 m/s", "--length", "20m", "--sample", "2kHz", "-q", "-o", "c.csv"],
    checks=[pred(lambda r: abs(len(r.csv("c.csv")) - 4001) <= 2 or len(r.csv("c.csv")), "2 s at 2 kHz: about 4001 rows")],
))

# --- The shipped models check and run; every command's happy path. ----------------------------
for mdl in ("drop_test", "stowage_box", "stowage_box_hotspots", "sand_column", "sand_column_drop", "imu_log"):
    add(dict(id=f"base.check.{mdl}", cat="0", expect="runs", files={}, cmd=["stow", "check", f"{{models}}/{mdl}.stow"]))
for stage in ("--ast", "--ir", "--clif"):
    add(dict(id=f"base.emit{stage}", cat="0", expect="runs", files={"m.stow": drop_model()},
             cmd=["stow", "emit", stage, "m.stow"],
             checks=[pred(lambda r: len(r.stdout) > 100, "a listing")] + ([pred(lambda r: bool(r.json), "JSON")] if stage == "--ast" else [])))
for sh in ("bash", "zsh", "fish", "elvish", "powershell"):
    add(dict(id=f"base.completions.{sh}", cat="0", expect="runs", files={}, cmd=["stow", "completions", sh],
             checks=[pred(lambda r: "check" in r.stdout and "merge" in r.stdout, "completes the commands")]))
add(dict(id="base.report.html", cat="0", expect="runs", files={"m.stow": drop_model()},
         cmd=["stow", "report", "m.stow", "-q", "-o", "r.html"],
         checks=[pred(lambda r: "<html" in r.text("r.html").lower() and "906" in r.text("r.html") or "no html", "an HTML page")]))
add(dict(id="base.plot.run_svg", cat="0", expect="runs", files={"m.stow": drop_model()},
         cmd=["stow", "plot", "run", "m.stow", "-q", "-o", "p.svg"],
         checks=[pred(lambda r: r.text("p.svg").lstrip().startswith("<svg") or r.text("p.svg")[:60], "an SVG")]))
add(dict(id="base.plot.run_png", cat="0", expect="runs", files={"m.stow": drop_model()},
         cmd=["stow", "plot", "run", "m.stow", "-q", "-o", "p.png", "--size", "400x300"],
         checks=[pred(lambda r: r.file("p.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", "a PNG")]))
add(dict(id="base.plot.material", cat="0", expect="runs", files={},
         cmd=["stow", "plot", "material", "steel_uml(uts = 300 MPa)", "-q", "-o", "p.svg"], checks=[exists("p.svg")]))
add(dict(id="base.plot.fatigue", cat="0", expect="runs", files={"tri.csv": tri, "m.stow": tri_fatigue_model()},
         cmd=["stow", "plot", "fatigue", "m.stow", "-q", "-o", "p.svg"], checks=[exists("p.svg")]))
add(dict(id="base.plot.rainflow", cat="0", expect="runs", files={"s.csv": series_csv(astm)},
         cmd=["stow", "plot", "rainflow", "s.csv", "--column", "x", "-q", "-o", "p.svg"], checks=[exists("p.svg")]))
add(dict(id="base.run.fix_zero_spring_documented", cat="0", expect="runs", timeout=40, files={"m.stow": drop_model()},
         pre=[["stow", "run", "m.stow", "-q", "--out", "ref"]],
         cmd=["stow", "fit", "m.stow", "--reference", "ref/timeseries.csv", "--column", "contact", "--fix", "bag.ratio=0.99",
              "--fix", "bag.k=0 N/m", "--fix", "bag.c=0 N*s/m", "--vary", "bag.k_contact,bag.c_contact", "--max-evaluations", "30"]))

# --- A flexible shelf carries bag and plate: contact 91 g, shelf load (91 + 12.6) g. ---------
FLEX = """use cargo.sand_bag
vehicle ground { motion = stationary(g = 9.81 m/s^2) }
mount box on ground { at = (0, 0, 0) m; shelf = flexible(mass = 12.6 kg, stiffness = 5 MN/m, damping = 500 N*s/m) }
cargo bag = sand_bag() in box
output contact = bag.force
output shelf = box.shelf.force
output q = box.shelf.q
simulate { until = 0.5 s }
"""
add(dict(id="base.flexible_shelf.settled", cat="0", expect="runs", files={"m.stow": FLEX},
         cmd=["stow", "run", "m.stow", "--json"],
         checks=[json_close("outputs.contact.mean", 91 * 9.81, rel=1e-6), json_close("outputs.shelf.mean", 103.6 * 9.81, rel=1e-6),
                 json_close("outputs.q.mean", -103.6 * 9.81 / 5e6, rel=1e-6)]))
add(dict(id="base.particle_column.settled", cat="0", expect="runs",
         files={"m.stow": settled_model(bag="particle_column(n = 20)").replace("use cargo.sand_bag", "use cargo.particle_column")},
         cmd=["stow", "run", "m.stow", "--json"], checks=[json_close("outputs.contact.mean", SETTLED_BAG, rel=1e-6)]))
add(dict(id="base.free_fall_no_contact", cat="0", expect="runs",
         files={"m.stow": "model m() { particle p { mass = 1 kg } }\nvehicle g { motion = stationary(g = 9.81 m/s^2) }\nmount b on g { at = (0, 0, 0) m }\ncargo c = m() in b { start = { p = 0 m }; velocity = { p = 3 m/s } }\noutput q = c.p.q\nsimulate { until = 1 s }\n"},
         cmd=["stow", "run", "m.stow", "--json"],
         checks=[json_close("outputs.q.max", 9 / (2 * 9.81), rel=1e-6), json_close("outputs.q.min", 3 - 0.5 * 9.81, rel=1e-6)],
         why="thrown up at 3 m/s: apex v^2/2g, q(1 s) = 3 - g/2"))
# More contacts than one 64-bit word of mode bits: the mode is as wide as the scenario needs.
add(dict(id="base.contacts_130_settled", cat="0", expect="runs",
         files={"m.stow": "model w() {\n    particle p { mass = 1 kg }\n    contact f: p on shelf { stiffness = 1 MN/m }\n}\nvehicle g { motion = stationary }\nmount b on g { at = (0, 0, 0) m }\n"
                + "".join(f"cargo c{i} = w() in b {{ start = settled }}\n" for i in range(130))
                + "output first = c0.f.force\noutput last = c129.f.force\nsimulate { until = 0.1 s }\n"},
         cmd=["stow", "run", "m.stow", "--json"],
         checks=[json_close("outputs.first.mean", 9.80665, rel=1e-9), json_close("outputs.last.mean", 9.80665, rel=1e-9)],
         why="130 settled particles, each on its own contact: every contact (bit 129 too) carries m g"))


# --- The JIT and the interpreter agree to the bit (ARCHITECTURE.md), on odd expressions too. ---
def same_outputs(r):
    a, b = r.json["outputs"], r.other.json["outputs"]
    return a == b or {k: (a[k], b.get(k)) for k in a if a[k] != b.get(k)}


for name, out in [("min_max", "output x = min(bag.force, 1 kN) + max(bag.force, 2 kN)"),
                  ("abs_neg", "output x = abs(-bag.lower.v) * 1 kg"),
                  ("pow_int", "output x = (bag.lower.q / 1 m) ^ 3 * 1 m"),
                  ("trig", "output x = sin(bag.lower.q / 1 mm) + cos(bag.lower.v / 1 m*s^-1) + tan(bag.lower.q / 1 m)"),
                  ("exp_ln", "output x = exp(-bag.force / 1 kN) + ln(1 + bag.force / 1 N)"),
                  ("if_runtime", "output x = if bag.force > 1 kN { bag.force } else { 0 N - bag.force }"),
                  ("sqrt_neg_nan", "output x = sqrt(bag.lower.q / 1 m)"),
                  ("div_zero", "output x = 1 / (bag.force / 1 N)"),
                  ("min_nan", "output x = min(sqrt(bag.lower.q / 1 m), 1)"),
                  ("chain", "output x = ((bag.force / 1 N) ^ 2 - (bag.force / 1 N) * (bag.force / 1 N)) / (1 + abs(bag.lower.q / 1 m))")]:
    add(dict(id=f"base.backend_equal.{name}", cat="0", expect="clean",
             files={"m.stow": drop_model(outputs=f"output contact = bag.force\n{out}", sim="until = 0.5 s")},
             cmd=["stow", "run", "m.stow", "--json"], cmd2=["stow", "run", "m.stow", "--json", "--backend", "interp"],
             checks=[pred(same_outputs, "JIT and interpreter give the same summary")]))
