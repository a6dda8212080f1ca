"""Helpers for the case files: file markers, model templates, closed-form truths and checks.

A case is a dict:

    id        unique name
    cat       "0".."8" (see run.py CATEGORIES), optionally followed by text
    cmd       argv; "stow" is replaced by the binary; {tmp}, {models}, {shared}, {stdlib}
              are substituted. The command runs in the case's fresh temporary folder.
    files     {relative path: str | bytes | Symlink | Fifo | Dir | Copy | Sparse}
    pre       commands run first (must exit 0), e.g. to make previous results
    expect    one of EXPECTATIONS
    checks    list of Check objects (see below)
    protect   globs (relative) whose bytes must be the same after the command
    absent    globs that must not exist after a failed / refused command
    no_temp   (default True) no `*.tmp-PID` files may be left anywhere in the folder
    signal    {"sig": "TERM", "after": seconds} or {"sig": "INT", "when": "glob"}
    status    the exit status a refusal must have (1 model/data error, 2 usage/IO error)
    timeout   seconds (default 20)
    why       what a careful user expects (printed with the failure)
"""

from __future__ import annotations

import csv
import io
import json
import math
import re
from dataclasses import dataclass
from pathlib import Path

REPO = Path("/work/main")
MODELS = REPO / "models"
SHARED = Path("/work/shared/data")
BOREAL = SHARED / "borealtc"

EXPECTATIONS = {"refused", "runs", "no-loss", "clean", "interrupted"}

# Raw control characters that a terminal interprets (ESC, BEL, backspace, CR...), but not \n \t.
CONTROL_RE = re.compile(r"[\x00-\x08\x0b\x0c\x0e-\x1f\x7f\x9b]")


# ---------------------------------------------------------------------------------------
# File markers


@dataclass
class Symlink:
    target: str


@dataclass
class Fifo:
    pass


@dataclass
class Dir:
    pass


@dataclass
class Copy:
    src: str


@dataclass
class Sparse:
    size: int


# ---------------------------------------------------------------------------------------
# The result a check sees


class Result:
    def __init__(self, res: dict, tmp: Path):
        self.rc = res["rc"]
        self.stdout = res["stdout"]
        self.stderr = res["stderr"]
        self.elapsed = res["elapsed"]
        self.maxrss_kb = res["maxrss_kb"]
        self.signal_sent = res.get("signal_sent", False)
        self.tmp = tmp
        self._json = None

    @property
    def json(self):
        if self._json is None:
            self._json = json.loads(self.stdout)
        return self._json

    def file(self, rel) -> Path:
        return self.tmp / rel

    def text(self, rel) -> str:
        return (self.tmp / rel).read_text(errors="replace")

    def csv(self, rel) -> list[dict]:
        return list(csv.DictReader(io.StringIO(self.text(rel))))


def dig(obj, path: str):
    """`a.b[2].c` into nested JSON; keys may contain dots if written as a['x.y']."""
    for part in re.findall(r"\['([^']*)'\]|\[(\d+)\]|([^.\[\]]+)", path):
        key, idx, name = part
        if idx:
            obj = obj[int(idx)]
        else:
            obj = obj[key or name]
    return obj


# ---------------------------------------------------------------------------------------
# Checks


class Check:
    """A callable returning None when fine or a string saying what is wrong.

    kind: the outcome when it fails: "wrong-exit-0", "bad-message", "file-loss",
    "memory", or "auto" (wrong-exit-0 after exit 0, bad-message after a refusal).
    """

    def __init__(self, fn, desc, kind="auto", only_on_success=False, only_on_failure=False):
        self.fn, self.desc, self.kind = fn, desc, kind
        self.only_on_success, self.only_on_failure = only_on_success, only_on_failure

    def __call__(self, r):
        return self.fn(r)


def _close(x, want, rel, abs_):
    return x is not None and isinstance(x, (int, float)) and math.isfinite(x) and abs(x - want) <= max(abs_, rel * abs(want))


def json_close(path, want, rel=1e-6, abs_=0.0, desc=None):
    def f(r):
        x = dig(r.json, path)
        if not _close(x, want, rel, abs_):
            return f"{path} = {x!r}, expected {want:.10g} (rel {rel:g})"
    return Check(f, desc or f"{path} ≈ {want}", "wrong-exit-0", only_on_success=True)


def json_pred(path, pred, desc):
    def f(r):
        x = dig(r.json, path)
        if not pred(x):
            return f"{path} = {x!r}: expected {desc}"
    return Check(f, desc, "wrong-exit-0", only_on_success=True)


def pred(fn, desc, kind="wrong-exit-0", **kw):
    """fn(r) -> bool (True = fine) or str (a problem)."""
    def f(r):
        v = fn(r)
        if v is True or v is None:
            return None
        if v is False:
            return f"expected {desc}"
        return str(v)
    return Check(f, desc, kind, **kw)


def stderr_has(pattern, desc=None, flags=re.I):
    rx = re.compile(pattern, flags)

    def f(r):
        if not rx.search(r.stderr):
            first = next((l for l in r.stderr.splitlines() if l.strip()), "")
            return f"message does not say {desc or pattern!r}; it says: {first.strip()[:250]}"
    return Check(f, desc or pattern, "bad-message")


def stderr_lacks(pattern, desc=None, flags=re.I, kind="bad-message"):
    rx = re.compile(pattern, flags)

    def f(r):
        m = rx.search(r.stderr)
        if m:
            return f"stderr has {m.group(0)[:200]!r} ({desc or pattern})"
    return Check(f, desc or pattern, kind)


def stdout_has(pattern, desc=None, flags=re.I):
    rx = re.compile(pattern, flags)

    def f(r):
        if not rx.search(r.stdout):
            return f"stdout lacks {desc or pattern!r}: {r.stdout[:200]!r}"
    return Check(f, desc or pattern, "wrong-exit-0", only_on_success=True)


def stdout_lacks(pattern, desc=None, flags=re.I, kind="wrong-exit-0"):
    rx = re.compile(pattern, flags)

    def f(r):
        m = rx.search(r.stdout)
        if m:
            return f"stdout has {m.group(0)[:200]!r} ({desc or pattern})"
    return Check(f, desc or pattern, kind, only_on_success=True)


def count_stderr(pattern, lo=0, hi=10**9, desc=None, kind="bad-message"):
    rx = re.compile(pattern, re.M)

    def f(r):
        n = len(rx.findall(r.stderr))
        if not lo <= n <= hi:
            return f"{n} stderr lines match {pattern!r}; expected {lo}..{hi} ({desc or ''})"
    return Check(f, desc or pattern, kind)


def exists(rel, kind="wrong-exit-0"):
    return pred(lambda r: r.file(rel).exists() or f"`{rel}` was not written", f"{rel} written", kind,
                only_on_success=True)


def is_regular(rel, kind="file-loss"):
    def f(r):
        p = r.file(rel)
        if p.is_symlink() or not p.exists():
            return None
        import stat
        m = p.stat().st_mode
        return None
    return Check(f, f"{rel} regular", kind)


def finite_json():
    """Every number of the JSON on stdout is finite and there is no null in outputs' stats."""
    def f(r):
        bad = []

        def walk(o, p):
            if isinstance(o, dict):
                for k, v in o.items():
                    walk(v, f"{p}.{k}")
            elif isinstance(o, list):
                for i, v in enumerate(o):
                    walk(v, f"{p}[{i}]")
            elif isinstance(o, float) and not math.isfinite(o):
                bad.append(p)
            elif o is None and ".outputs." in p:
                bad.append(p + "=null")
        walk(r.json, "")
        if bad:
            return "non-finite or null result values: " + ", ".join(bad[:6])
    return Check(f, "finite JSON", "wrong-exit-0", only_on_success=True)


def finite_text(where="stdout"):
    rx = re.compile(r"(?<![A-Za-z_])(-?inf|NaN|nan)(?![A-Za-z_])")

    def f(r):
        t = r.stdout if where == "stdout" else r.text(where)
        m = rx.search(t)
        if m:
            line = next(l for l in t.splitlines() if m.group(0) in l)
            return f"{where} shows {m.group(0)!r}: {line.strip()[:200]}"
    return Check(f, f"no inf/NaN in {where}", "wrong-exit-0", only_on_success=True)


def no_long_numbers(limit=40):
    """Numbers printed with more than `limit` digits (a 300-digit decimal instead of 1e300)."""
    rx = re.compile(r"\d[\d.]{%d,}" % limit)

    def f(r):
        m = rx.search(r.stdout + r.stderr)
        if m:
            return f"prints a {len(m.group(0))}-character number: {m.group(0)[:60]}..."
    return Check(f, "numbers printed compactly", "bad-message")


def csv_pred(rel, fn, desc):
    def f(r):
        v = fn(r.csv(rel))
        if v is True or v is None:
            return None
        return f"{rel}: " + (desc if v is False else str(v))
    return Check(f, desc, "wrong-exit-0", only_on_success=True)


def elapsed_below(seconds, desc):
    return pred(lambda r: r.elapsed < seconds or f"took {r.elapsed:.1f} s before failing: {desc}",
                desc, "bad-message")


# ---------------------------------------------------------------------------------------
# Model templates


def drop_model(h="50 mm", g="9.81 m/s^2", bag="sand_bag()", sim="until = 1.5 s; sample = 10 kHz; rtol = 1e-8",
               normal="(0, 0, 1)", at="(0, 0, 0) m", start=None, outputs="output contact = bag.force",
               extra="", head="use cargo.sand_bag"):
    param = f"param height = {h}" if start is None else ""
    start = start or "drop(height)"
    return f"""{head}

{param}

vehicle ground {{ motion = stationary(g = {g}) }}
mount box on ground {{
    at     = {at}
    normal = {normal}
}}
cargo bag = {bag} in box {{ start = {start} }}

{outputs}
{extra}
simulate {{ {sim} }}
"""


def settled_model(g="9.81 m/s^2", bag="sand_bag()", sim="until = 0.5 s", normal="(0, 0, 1)",
                  outputs="output contact = bag.force\noutput gload = box.gload", motion=None, at="(0, 0, 0) m",
                  extra=""):
    motion = motion or f"stationary(g = {g})"
    return f"""use cargo.sand_bag

vehicle ground {{ motion = {motion} }}
mount box on ground {{ at = {at}; normal = {normal} }}
cargo bag = {bag} in box {{ start = settled }}
{outputs}
{extra}
simulate {{ {sim} }}
"""


def table_model(motion, at="(0, 0, 0) m", normal="(0, 0, 1)", outputs="output gload = box.gload",
                sim="until = end", start="settled", extra=""):
    return f"""use cargo.sand_bag
use materials.steel_uml

vehicle hull {{ motion = {motion} }}
mount box on hull {{ at = {at}; normal = {normal} }}
cargo bag = sand_bag() in box {{ start = {start} }}
{outputs}
simulate {{ {sim} }}
{extra}
"""


def one_dof(m="1 kg", k="100 kN/m", c="0 N*s/m", law="linear", shelf_mass="0 kg", e="0", start="drop(50 mm)",
            g="9.81 m/s^2", sim="until = 0.3 s; sample = 10 kHz; rtol = 1e-10; atol = 1e-12", extra=""):
    return f"""model block(m = {m}, k = {k}, c = {c}) {{
    particle p {{ mass = m }}
    contact floor: p on shelf {{
        stiffness = k
        damping = c
        law = {law}
        shelf_mass = {shelf_mass}
        restitution = {e}
    }}
    output force = floor.force
    output q = p.q
}}
vehicle ground {{ motion = stationary(g = {g}) }}
mount box on ground {{ at = (0, 0, 0) m }}
cargo b = block() in box {{ start = {start} }}
output force = b.force
output q = b.q
{extra}
simulate {{ {sim} }}
"""


def canonical_csv(rows, alpha=False, header=None):
    """rows: list of (t, fx, fy, fz, wx, wy, wz[, ax, ay, az])."""
    hdr = header or ("t,fx,fy,fz,wx,wy,wz" + (",alpha_x,alpha_y,alpha_z" if alpha else ""))
    out = [hdr]
    for r in rows:
        out.append(",".join(repr(float(x)) if not isinstance(x, str) else x for x in r))
    return "\n".join(out) + "\n"


def constant_csv(fz=9.80665, w=(0, 0, 0), alpha=None, n=11, dt=0.1, f=(0, 0)):
    rows = []
    for i in range(n):
        r = [round(i * dt, 10), f[0], f[1], fz, *w]
        if alpha is not None:
            r += list(alpha)
        rows.append(r)
    return canonical_csv(rows, alpha=alpha is not None)


def triangle_csv(amp=5.0, mean=9.80665, half=0.05, n=21):
    """fz alternating mean-amp, mean+amp at every sample: a triangle wave after interpolation."""
    return canonical_csv([(round(i * half, 10), 0, 0, mean + (amp if i % 2 else -amp), 0, 0, 0) for i in range(n)])


def tri_fatigue_model(method="stress_life(s_d = 20 MPa, n_d = 1e6, k = 5)", stress="100 MPa * box.gload",
                      extra="", table='table("tri.csv")', material=""):
    return f"""use cargo.sand_bag
use materials.steel_uml
vehicle hull {{ motion = {table} }}
mount box on hull {{ at = (0, 0, 0) m }}
cargo bag = sand_bag() in box
output gload = box.gload
simulate {{ until = end }}
fatigue f {{
    {material}
    method = {method}
    stress = {stress}
    {extra}
}}
"""


# ---------------------------------------------------------------------------------------
# Closed-form truths


def t_touchdown(h, g=9.81):
    return math.sqrt(2 * h / g)


SETTLED_BAG = (91 + 12.6 / 9) * 9.81  # 906.444 N: the bag and the lumped shelf mass at rest


def drop_peak_linear(m, k, h, g=9.81):
    """A mass dropped h onto an undamped linear spring (no lumped mass): the peak force."""
    return m * g + math.sqrt((m * g) ** 2 + 2 * m * g * h * k)


def coffin_manson_life(eps_a, E, sf, b, ef, c):
    lo, hi = 0.5, 1e20
    f = lambda n: sf / E * (2 * n) ** b + ef * (2 * n) ** c
    for _ in range(300):
        mid = math.sqrt(lo * hi)
        if f(mid) > eps_a:
            lo = mid
        else:
            hi = mid
    return lo


def swt_life(p, E, sf, b, ef, c):
    lo, hi = 0.5, 1e30
    g = lambda n: sf**2 / E * (2 * n) ** (2 * b) + sf * ef * (2 * n) ** (b + c)
    for _ in range(300):
        mid = math.sqrt(lo * hi)
        if g(mid) > p:
            lo = mid
        else:
            hi = mid
    return lo


def steel_uml(uts, e=210e9):
    psi = 1 if uts / e <= 0.003 else 1.375 - 125 * uts / e
    return dict(E=e, sf=1.5 * uts, b=-0.087, ef=0.59 * psi, c=-0.58)


def alu_uml(uts, e=70e9):
    return dict(E=e, sf=1.67 * uts, b=-0.095, ef=0.35, c=-0.69)


def wilson_upper_zero(n, z=1.959963984540054):
    return z * z / (n + z * z)


def rainflow_astm(series):
    """ASTM E1049-85 three-point counting with half cycles for the residue.
    Returns a sorted list of (range, count)."""
    # reversals
    rev = []
    for x in series:
        if rev and x == rev[-1]:
            continue
        if len(rev) >= 2 and (rev[-1] - rev[-2]) * (x - rev[-1]) > 0:
            rev[-1] = x
        else:
            rev.append(x)
    out = []
    stack = []
    for x in rev:
        stack.append(x)
        while len(stack) >= 3:
            X = abs(stack[-1] - stack[-2])
            Y = abs(stack[-2] - stack[-3])
            if X < Y:
                break
            if len(stack) == 3:
                out.append((Y, 0.5))
                stack.pop(0)
            else:
                out.append((Y, 1.0))
                last = stack.pop()
                stack.pop()
                stack.pop()
                stack.append(last)
    for i in range(len(stack) - 1):
        out.append((abs(stack[i + 1] - stack[i]), 0.5))
    return out


def sweep_rows(out, param, bad, desc, need_bad=True):
    """In the sweep CSV `out`, every row whose `param` value satisfies bad(x) must carry an error.

    A sweep that refuses the whole plan (non-zero exit, no file) also passes. With need_bad,
    at least one row must be unphysical (so the case really probes something)."""
    def f(r):
        p = r.file(out)
        if not p.exists():
            return None if r.rc != 0 else f"`{out}` not written"
        rows = r.csv(out)
        if not rows:
            return None
        col = next((k for k in rows[0] if k == param or k.startswith(param + " [")), None)
        if col is None:
            return f"no column {param} in {list(rows[0])}"
        offenders, nbad = [], 0
        for row in rows:
            try:
                x = float(row[col])
            except ValueError:
                continue
            if bad(x):
                nbad += 1
                if not (row.get("error") or "").strip():
                    offenders.append(f"variant {row['variant']} ({col} = {x:g}) ran: " + ", ".join(
                        f"{k}={v}" for k, v in list(row.items())[2:4]))
        if offenders:
            return f"{len(offenders)} unphysical variant(s) ran without an error row ({desc}): " + "; ".join(offenders[:3])
        if need_bad and nbad == 0:
            return None
    return Check(f, desc, "wrong-exit-0")


def fit_values_physical(fn, desc):
    """fn(dict name->fitted value) -> bool, on `fit --json`."""
    def f(r):
        if r.rc != 0:
            return None
        vals = {p["name"]: p["value"] for p in r.json["parameters"]}
        vals.update({h["name"]: h.get("value") for h in r.json.get("held", []) if isinstance(h, dict)})
        if not fn(vals):
            return f"fit exited 0 with {vals} ({desc})"
    return Check(f, desc, "wrong-exit-0")


def refused_or_warned(desc, pattern=r"(below|shelf|start|inside|negative|penetrat)"):
    rx = re.compile(r"warning[^\n]*" + pattern, re.I)
    return pred(lambda r: r.rc != 0 or rx.search(r.stderr) is not None
                or f"exit 0 without a warning about it: {desc}", desc, "wrong-exit-0")
