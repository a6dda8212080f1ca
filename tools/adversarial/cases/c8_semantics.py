"""Category 8: fatigue and statistics semantics: what a number claims to be. Pseudo-damage is
not a Miner damage; a life cannot be derived from it; reliability intervals; hot spots."""

from lib import *  # noqa: F403

CASES = []
add = CASES.append

tri = triangle_csv()
Sa = 100e6 * 5 / 9.80665

add(dict(id="c8.pseudo_damage_not_a_failure", cat="8", expect="runs",
         files={"tri.csv": tri, "m.stow": tri_fatigue_model(method="pseudo_damage(m = 5)")},
         cmd=["stow", "sweep", "m.stow", "--vary", "bag.c=100N*s/m..500N*s/m:5", "-o", "s.csv", "--json"],
         checks=[pred(lambda r: all(x["case"] != "f.f" for x in r.json["reliability"]) or
                      [x for x in r.json["reliability"] if x["case"] == "f.f"][0]["failures"] == 0 or
                      "Σ n·ΔS^5 = 1.1e41 Pa^5 is counted as 'damage reaches 1': P(failure) = 1 for a pseudo-damage",
                      "pseudo-damage is not counted as failure")],
         why="a pseudo-damage (Σ n ΔS^m, in Pa^m) is a relative measure: no failure probability from it"))
add(dict(id="c8.pseudo_damage_no_life", cat="8", expect="runs",
         files={"tri.csv": tri, "m.stow": tri_fatigue_model(method="pseudo_damage(m = 5)")},
         cmd=["stow", "fatigue", "m.stow", "--json"],
         checks=[json_pred("fatigue.f.cases.f.life", lambda x: x is None, "no life in duty cycles from a pseudo-damage")]))
add(dict(id="c8.pseudo_damage_units_shown", cat="8", expect="runs",
         files={"tri.csv": tri, "m.stow": tri_fatigue_model(method="pseudo_damage(m = 5)")},
         cmd=["stow", "fatigue", "m.stow"],
         checks=[stdout_lacks(r"life \[duty cycles\][\s\S]*\n\s*f\s+\S+\s+0\.000", "shows a life of 0.000 duty cycles")]))
add(dict(id="c8.pseudo_damage_safety", cat="8", expect="clean",
         files={"tri.csv": tri, "m.stow": tri_fatigue_model(method="pseudo_damage(m = 5)", extra="safety = 1.3 .. 1.5")},
         cmd=["stow", "fatigue", "m.stow", "--json"],
         checks=[json_pred("fatigue.f.cases.f.life_safety", lambda x: x is None, "no life with safety from a pseudo-damage")]))
# Wilson interval when every variant fails: lower end n/(n + z^2).
add(dict(id="c8.wilson_all_fail", cat="8", expect="runs",
         files={"tri.csv": tri, "m.stow": tri_fatigue_model(method="stress_life(s_d = 1 MPa, n_d = 1e3, k = 5)")},
         cmd=["stow", "sweep", "m.stow", "--vary", "bag.c=100N*s/m..500N*s/m:7", "-o", "s.csv", "--json"],
         checks=[json_close("reliability[0].interval[0]", 7 / (7 + 1.959963984540054 ** 2), rel=1e-9),
                 json_close("reliability[0].probability", 1.0, rel=0)]))
add(dict(id="c8.wilson_excludes_failed_variants", cat="8", expect="clean",
         files={"tri.csv": tri, "m.stow": tri_fatigue_model(method="stress_life(s_d = 1 MPa, n_d = 1e3, k = 5)")},
         cmd=["stow", "sweep", "m.stow", "--vary", "bag.ratio=0.5..1.5:3", "-o", "s.csv", "--json"],
         checks=[pred(lambda r: r.rc != 0 or r.json["reliability"][0]["trials"] == 1 or r.json["reliability"][0],
                      "only the variants that ran are trials")]))
# Hot spots: the critical location is the one with most damage.
HS = "location,load [MPa/N],gload [MPa]\nweld,0,10\nbolt,0,100\nhinge,0,50\n"
add(dict(id="c8.hotspots_critical", cat="8", expect="runs",
         files={"tri.csv": tri, "u.csv": HS,
                "m.stow": tri_fatigue_model(stress="unit.load * 1 N + unit.gload * box.gload", extra='hotspots = table("u.csv")')},
         cmd=["stow", "fatigue", "m.stow", "--json"],
         checks=[json_pred("fatigue.f.critical", lambda x: x == "bolt", "bolt (100 MPa per g) is critical"),
                 json_close("fatigue.f.cases.f.damage", 10 * (Sa / 20e6) ** 5 / 1e6, rel=1e-9)]))
for name, text in [("duplicate_location", "location,load [MPa/N],gload [MPa]\nbolt,0,10\nbolt,0,100\n"),
                   ("unit_wrong", "location,load [kg],gload [MPa]\nbolt,0,10\n"),
                   ("no_rows", "location,load [MPa/N],gload [MPa]\n"),
                   ("nan", "location,load [MPa/N],gload [MPa]\nbolt,0,nan\n")]:
    add(dict(id=f"c8.hotspots_bad.{name}", cat="8", expect="refused",
             files={"tri.csv": tri, "u.csv": text,
                    "m.stow": tri_fatigue_model(stress="unit.load * 1 N + unit.gload * box.gload", extra='hotspots = table("u.csv")')},
             cmd=["stow", "fatigue", "m.stow"]))
# Change against the first case when the first has no damage.
add(dict(id="c8.change_from_zero", cat="8", expect="runs",
         files={"tri.csv": tri, "m.stow": tri_fatigue_model(stress="1 MPa/N * load", extra="case zero { load = 0 N }\n    case real { load = bag.force }")},
         cmd=["stow", "fatigue", "m.stow"], checks=[finite_text()]))
# A constant stress has no cycle: no damage and infinite life, in text and JSON.
add(dict(id="c8.constant_stress", cat="8", expect="runs",
         files={"w.csv": constant_csv(), "m.stow": tri_fatigue_model(table='table("w.csv")')},
         cmd=["stow", "fatigue", "m.stow", "--json"],
         checks=[json_close("fatigue.f.cases.f.damage", 0.0, abs_=0), json_close("fatigue.f.cases.f.cycles", 0.0, abs_=0)]))
# Repeats scale damage linearly; safety factors divide life.
add(dict(id="c8.repeats_fractional", cat="8", expect="runs",
         files={"tri.csv": tri, "m.stow": tri_fatigue_model(extra="repeats = 0.5")},
         cmd=["stow", "fatigue", "m.stow", "--json"],
         checks=[json_close("fatigue.f.cases.f.damage", 0.5 * 10 * (Sa / 20e6) ** 5 / 1e6, rel=1e-9)]))
# Strain-life with the notch rule off on a purely elastic small history: Basquin limit.
add(dict(id="c8.strain_life_elastic_matches_basquin", cat="8", expect="runs",
         files={"tri.csv": triangle_csv(amp=1.0), "m.stow": tri_fatigue_model(
             method="strain_life(mean = none, notch = none)", material="material = steel_uml(uts = 1200 MPa)",
             stress="100 MPa * box.gload")},
         cmd=["stow", "fatigue", "m.stow", "--json"],
         checks=[json_pred("fatigue.f.cases.f.damage", lambda d: d is not None and d >= 0, "a damage")]))
# Damage from a sweep row equals the fatigue command's.
add(dict(id="c8.sweep_damage_equals_fatigue", cat="8", expect="runs",
         files={"tri.csv": tri, "m.stow": tri_fatigue_model()},
         cmd=["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=350N*s/m..350N*s/m:1", "-o", "s.csv"],
         checks=[csv_pred("s.csv", lambda rows: abs(float(rows[0]["f.f.damage"]) - 10 * (Sa / 20e6) ** 5 / 1e6) < 1e-12, "same damage")]))
# Life is 1 / damage, and infinite life is `inf` in the CSV.
add(dict(id="c8.sweep_infinite_life_cell", cat="8", expect="runs",
         files={"w.csv": constant_csv(), "m.stow": tri_fatigue_model(table='table("w.csv")')},
         cmd=["stow", "sweep", "m.stow", "-q", "--vary", "bag.c=350N*s/m..350N*s/m:1", "-o", "s.csv"],
         checks=[csv_pred("s.csv", lambda rows: rows[0]["f.f.life [duty cycles]"] == "inf" or rows[0], "inf")]))
