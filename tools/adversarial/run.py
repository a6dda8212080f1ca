#!/usr/bin/env python3
"""Adversarial harness for `stow` (standard library only, Python 3.11).

Every case lives in `cases/*.py` (a list `CASES` of dicts built with the helpers of
`lib.py`). A case names a command line for the binary, the files it creates in a fresh
temporary folder, and an expectation; this script runs each case with a timeout and a memory
limit, classifies the outcome and prints a table and the failures with their reproducers.

    python3 tools/adversarial/run.py                       # every case, baseline binary
    python3 tools/adversarial/run.py --stow target/release/stow --only 'merge'
    python3 tools/adversarial/run.py --cat 5 --verbose --json-out /tmp/adv-results.json

See README.md beside this file for what each expectation and outcome means.
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import glob
import hashlib
import importlib.util
import json
import os
import re
import resource
import shlex
import shutil
import signal
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import lib  # noqa: E402  (the helpers the case files use)

DEFAULT_STOW = "/work/adv/stow-baseline"
MEM_LIMIT = 4 * 1024**3          # RLIMIT_AS of every run
MEM_FLAG_KB = 1_500_000          # a run whose peak RSS exceeds this is flagged "memory"

OUTCOMES = [
    "handled",
    "wrong-exit-0",     # exit 0 with a wrong or non-physical result, or a bad input accepted
    "wrongly-refused",  # a well-posed input refused
    "panic",            # `panicked at`, exit 101, abort, killed by a signal
    "timeout",
    "memory",           # allocation failure, out of memory, or peak RSS above the flag
    "file-loss",        # previous results lost, half-written sets, temp files left, inputs overwritten
    "bad-message",      # a refusal that does not point at the mistake, wrong exit status, raw control characters
]

CATEGORIES = {
    "0": "0 well-posed baseline",
    "1": "1 physical constraints",
    "2": "2 arithmetic overflow",
    "3": "3 inputs ignored",
    "4": "4 bounded time/memory",
    "5": "5 files",
    "6": "6 error messages",
    "7": "7 warnings",
    "8": "8 fatigue/statistics semantics",
}


# ---------------------------------------------------------------------------------------
# Loading cases


def load_cases() -> list[dict]:
    cases = []
    for path in sorted((HERE / "cases").glob("*.py")):
        spec = importlib.util.spec_from_file_location(f"cases_{path.stem}", path)
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        for c in mod.CASES:
            c = dict(c)
            c["source"] = path.name
            cases.append(c)
    ids = [c["id"] for c in cases]
    dups = {i for i in ids if ids.count(i) > 1}
    if dups:
        raise SystemExit(f"duplicate case ids: {sorted(dups)}")
    for c in cases:
        if c.get("expect") not in lib.EXPECTATIONS:
            raise SystemExit(f"case {c['id']}: unknown expectation {c.get('expect')!r}")
        if str(c.get("cat", ""))[:1] not in CATEGORIES:
            raise SystemExit(f"case {c['id']}: unknown category {c.get('cat')!r}")
    return cases


# ---------------------------------------------------------------------------------------
# Preparing a case's folder


def materialise(tmp: Path, files: dict) -> None:
    for rel, spec in files.items():
        p = tmp / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(spec, lib.Symlink):
            os.symlink(spec.target, p)
        elif isinstance(spec, lib.Fifo):
            os.mkfifo(p)
        elif isinstance(spec, lib.Dir):
            p.mkdir(parents=True, exist_ok=True)
        elif isinstance(spec, lib.Copy):
            shutil.copyfile(spec.src, p)
        elif isinstance(spec, lib.Sparse):
            with open(p, "wb") as f:
                f.truncate(spec.size)
        elif isinstance(spec, bytes):
            p.write_bytes(spec)
        else:
            p.write_text(spec)


def subst(arg: str, tmp: Path, stow: str) -> str:
    return (
        arg.replace("{tmp}", str(tmp))
        .replace("{models}", str(lib.MODELS))
        .replace("{stdlib}", str(lib.REPO / "stdlib"))
        .replace("{shared}", str(lib.SHARED))
        .replace("{stow}", stow)
    )


def command(c: dict, tmp: Path, stow: str, cmd=None) -> list[str]:
    cmd = list(cmd if cmd is not None else c["cmd"])
    if cmd and cmd[0] == "stow":
        cmd[0] = stow
    return [subst(a, tmp, stow) for a in cmd]


def snapshot(tmp: Path, paths: list[str]) -> dict:
    snap = {}
    for rel in paths:
        for p in sorted(glob.glob(str(tmp / rel), recursive=True)) or [str(tmp / rel)]:
            q = Path(p)
            key = os.path.relpath(p, tmp)
            if q.is_symlink():
                snap[key] = ("link", os.readlink(q))
            elif q.is_fifo():
                snap[key] = ("fifo", "")
            elif q.is_dir():
                snap[key] = ("dir", tuple(sorted(os.listdir(q))))
            elif q.is_file():
                snap[key] = ("file", hashlib.sha256(q.read_bytes()).hexdigest())
            else:
                snap[key] = ("absent", "")
    return snap


def temp_leftovers(tmp: Path) -> list[str]:
    out = []
    for root, dirs, files in os.walk(tmp):
        for f in files + dirs:
            if re.search(r"\.tmp-\d+$|\.tmp$|\.partial$", f):
                out.append(os.path.relpath(os.path.join(root, f), tmp))
    return out


# ---------------------------------------------------------------------------------------
# Running one process with limits


def _limits(fsize=None):
    resource.setrlimit(resource.RLIMIT_AS, (MEM_LIMIT, MEM_LIMIT))
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
    # 2 GB of output files at most; a case may ask for less to simulate a full disk (EFBIG,
    # with SIGXFSZ ignored so that the write fails instead of killing the process).
    lim = fsize if fsize is not None else 2 * 1024**3
    resource.setrlimit(resource.RLIMIT_FSIZE, (lim, lim))
    if fsize is not None:
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)


def run_process(argv, cwd, timeout, stdin_data=None, sig=None, env=None, fsize=None):
    """Runs argv; returns dict(rc, stdout, stderr, elapsed, maxrss_kb, timed_out, signalled)."""
    out = tempfile.TemporaryFile()
    err = tempfile.TemporaryFile()
    inp = None
    if stdin_data is not None:
        inp = tempfile.TemporaryFile()
        inp.write(stdin_data.encode() if isinstance(stdin_data, str) else stdin_data)
        inp.seek(0)
    start = time.monotonic()
    full_env = dict(os.environ)
    full_env.pop("RUST_BACKTRACE", None)
    full_env["NO_COLOR"] = "1"
    full_env.update(env or {})
    pid = os.fork()
    if pid == 0:  # child
        try:
            os.setsid()
            _limits(fsize)
            os.chdir(cwd)
            os.dup2(inp.fileno() if inp else os.open(os.devnull, os.O_RDONLY), 0)
            os.dup2(out.fileno(), 1)
            os.dup2(err.fileno(), 2)
            os.execvpe(argv[0], argv, full_env)
        except BaseException as e:  # noqa: BLE001
            os.write(2, f"harness: cannot exec {argv[0]}: {e}\n".encode())
            os._exit(127)
    timed_out = False
    sent = False
    status = None
    rusage = None
    while True:
        wpid, st, ru = os.wait4(pid, os.WNOHANG)
        if wpid == pid:
            status, rusage = st, ru
            break
        now = time.monotonic() - start
        if sig and not sent:
            fire = False
            if sig.get("when"):
                if glob.glob(str(Path(cwd) / sig["when"]), recursive=True):
                    fire = True
            if now >= sig.get("after", 1e9):
                fire = True
            if fire:
                try:
                    os.kill(pid, getattr(signal, "SIG" + sig["sig"]))
                except ProcessLookupError:
                    pass
                sent = True
        if now > timeout:
            timed_out = True
            try:
                os.killpg(pid, signal.SIGKILL)  # the process group of the child we started
            except ProcessLookupError:
                pass
            _, st, ru = os.wait4(pid, 0)
            status, rusage = st, ru
            break
        time.sleep(0.002 if now < 0.2 else 0.01)
    elapsed = time.monotonic() - start
    if os.WIFEXITED(status):
        rc = os.WEXITSTATUS(status)
        signalled = None
    else:
        signalled = os.WTERMSIG(status)
        rc = -signalled

    def read(f, cap=8 * 1024 * 1024):
        f.seek(0)
        data = f.read(cap)
        return data.decode("utf-8", errors="replace")

    res = dict(
        rc=rc,
        stdout=read(out),
        stderr=read(err),
        elapsed=elapsed,
        maxrss_kb=rusage.ru_maxrss if rusage else 0,
        timed_out=timed_out,
        signalled=signalled,
        signal_sent=sent,
    )
    out.close()
    err.close()
    if inp:
        inp.close()
    return res


# ---------------------------------------------------------------------------------------
# Classification


PANIC_RE = re.compile(r"panicked at|RUST_BACKTRACE|stack backtrace|thread '.*' has overflowed")
MEM_RE = re.compile(r"memory allocation of \d+ bytes failed|out of memory|Cannot allocate memory|capacity overflow")


class Result(lib.Result):
    pass


def classify(c: dict, res: dict, tmp: Path, before: dict, stow: str, other=None):
    """Returns (outcome, detail)."""
    r = Result(res, tmp)
    r.other = Result(other, tmp) if other else None
    expect = c["expect"]
    if res["timed_out"]:
        return "timeout", f"no exit within {c.get('timeout', 20)} s"
    if MEM_RE.search(res["stderr"]) or res["maxrss_kb"] > MEM_FLAG_KB:
        return "memory", f"peak RSS {res['maxrss_kb'] // 1024} MB; " + _first_line(res["stderr"], MEM_RE)
    sig = c.get("signal")
    if PANIC_RE.search(res["stderr"]) or res["rc"] == 101 or (
        res["signalled"] is not None and not (sig and res["signal_sent"])
    ) or (res["rc"] == 134):
        return "panic", f"exit {res['rc']}; " + _first_line(res["stderr"], PANIC_RE)

    # Files that must be intact (inputs, previous results).
    protect = c.get("protect", [])
    if protect:
        after = snapshot(tmp, protect)
        changed = [k for k in set(before) | set(after) if before.get(k) != after.get(k)]
        if changed:
            return "file-loss", "changed or lost: " + ", ".join(sorted(changed))
    for rel in c.get("absent", []):
        if glob.glob(str(tmp / rel)):
            if res["rc"] != 0 or expect in ("refused", "no-loss"):
                return "file-loss", f"`{rel}` was written although the command failed or should have"
    if c.get("no_temp", True):
        left = temp_leftovers(tmp)
        if left:
            return "file-loss", "temporary files left: " + ", ".join(left)

    rc = res["rc"]
    if expect == "refused":
        if rc == 0:
            return "wrong-exit-0", c.get("why", "accepted an input that should be refused") + _summary(r)
        if rc not in (1, 2):
            return "bad-message", f"exit status {rc} (expected 1 or 2)"
        if not res["stderr"].strip() and not ("--json" in c["cmd"] and res["stdout"].strip()):
            return "bad-message", "refused with an empty stderr"
        want = c.get("status")
        if want is not None and rc not in (want if isinstance(want, (list, tuple)) else [want]):
            return "bad-message", f"exit status {rc}, expected {want}: " + _first_line(res["stderr"])
    elif expect == "runs":
        if rc != 0:
            return "wrongly-refused", f"exit {rc}: " + _first_line(res["stderr"])
    elif expect in ("clean", "no-loss"):
        quiet = rc in (1, 2) and not res["stderr"].strip() and not ("--json" in c["cmd"] and res["stdout"].strip())
        if (rc not in (0, 1, 2, 130, 143) and not (res["signal_sent"] and (rc < 0 or rc > 128))) or quiet:
            return "bad-message", f"exit {rc} with stderr {res['stderr'][:200]!r}"
    elif expect == "interrupted":
        pass

    for chk in c.get("checks", []):
        if chk.only_on_success and rc != 0:
            continue
        if chk.only_on_failure and rc == 0:
            continue
        try:
            problem = chk(r)
        except Exception as e:  # noqa: BLE001
            problem = f"check `{chk.desc}` raised {type(e).__name__}: {e}"
        if problem:
            kind = chk.kind
            if kind == "auto":
                kind = "wrong-exit-0" if rc == 0 else "bad-message"
            return kind, problem
    if res["stderr"] and lib.CONTROL_RE.search(res["stderr"]) and not c.get("allow_control"):
        return "bad-message", "stderr contains raw control characters: " + repr(
            lib.CONTROL_RE.search(res["stderr"]).group(0)
        )
    return "handled", ""


def _first_line(text: str, pat=None) -> str:
    lines = [l for l in text.splitlines() if l.strip()]
    if pat:
        for l in lines:
            if pat.search(l):
                return l.strip()[:300]
    return (lines[0].strip() if lines else "")[:300]


def _summary(r) -> str:
    s = (r.stdout or "").strip().splitlines()
    return (" | stdout: " + " / ".join(x.strip() for x in s[:6])[:400]) if s else ""


# ---------------------------------------------------------------------------------------
# One case


def run_case(c: dict, stow: str, keep: bool) -> dict:
    tmp = Path(tempfile.mkdtemp(prefix=f"adv-{re.sub(r'[^A-Za-z0-9_.-]', '_', c['id'])[:60]}-", dir="/tmp"))
    try:
        materialise(tmp, c.get("files", {}))
        for pre in c.get("pre", []):
            pr = run_process(command(c, tmp, stow, pre), tmp, 60)
            if pr["rc"] != 0 and not c.get("pre_may_fail"):
                return dict(id=c["id"], cat=c["cat"], outcome="harness-error",
                            detail=f"setup `{shlex.join(pre)}` exited {pr['rc']}: {pr['stderr'][:300]}",
                            argv=command(c, tmp, stow), case=c, res=pr)
        before = snapshot(tmp, c.get("protect", []))
        argv = command(c, tmp, stow)
        res = run_process(argv, tmp, c.get("timeout", 20), c.get("stdin"), c.get("signal"), c.get("env"), c.get("fsize"))
        other = None
        if c.get("cmd2"):
            other = run_process(command(c, tmp, stow, c["cmd2"]), tmp, c.get("timeout", 20))
        outcome, detail = classify(c, res, tmp, before, stow, other)
        if outcome == "handled" and c.get("known_good") is False:
            pass
        return dict(id=c["id"], cat=c["cat"], outcome=outcome, detail=detail, argv=argv, case=c, res=res)
    finally:
        if not keep:
            # remove FIFOs etc. safely: never follow symlinks out of tmp
            shutil.rmtree(tmp, ignore_errors=True)


# ---------------------------------------------------------------------------------------
# Reporting


def reproducer(r: dict) -> str:
    c = r["case"]
    lines = []
    for rel, spec in c.get("files", {}).items():
        if isinstance(spec, lib.Symlink):
            lines.append(f"    ln -s {spec.target} {rel}")
        elif isinstance(spec, lib.Fifo):
            lines.append(f"    mkfifo {rel}")
        elif isinstance(spec, lib.Dir):
            lines.append(f"    mkdir -p {rel}")
        elif isinstance(spec, lib.Copy):
            lines.append(f"    cp {spec.src} {rel}")
        elif isinstance(spec, lib.Sparse):
            lines.append(f"    truncate -s {spec.size} {rel}")
        else:
            text = spec.decode("latin-1") if isinstance(spec, bytes) else spec
            if len(text) > 700 or text.count("\n") > 25:
                text = "\n".join(text.splitlines()[:12]) + f"\n... ({len(text)} bytes)"
            lines.append(f"    --- {rel}\n" + "\n".join("      " + l for l in text.splitlines()))
    for pre in c.get("pre", []):
        lines.append("    $ " + shlex.join(pre))
    argv = list(c["cmd"])
    lines.append("    $ " + shlex.join(argv))
    if c.get("cmd2"):
        lines.append("    $ " + shlex.join(c["cmd2"]) + "    # compared with the first")
    if c.get("signal"):
        s = c["signal"]
        lines.append(f"    (send SIG{s['sig']} " + (f"when {s['when']} appears" if s.get("when") else f"after {s.get('after')} s") + ")")
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--stow", default=DEFAULT_STOW, help="the binary under test")
    ap.add_argument("--only", help="run only cases whose id matches this regular expression")
    ap.add_argument("--cat", help="run only these categories (digits, e.g. 15)")
    ap.add_argument("--jobs", type=int, default=2, help="cases run at once (at most 2)")
    ap.add_argument("--keep", action="store_true", help="keep each case's temporary folder")
    ap.add_argument("--verbose", "-v", action="store_true", help="print every case's outcome as it ends")
    ap.add_argument("--list", action="store_true", help="list the cases and exit")
    ap.add_argument("--json-out", help="write every outcome as JSON here")
    ap.add_argument("--no-repro", action="store_true", help="do not print the reproducers")
    args = ap.parse_args()

    stow = os.path.abspath(args.stow) if os.path.exists(args.stow) else args.stow
    cases = load_cases()
    if args.only:
        cases = [c for c in cases if re.search(args.only, c["id"])]
    if args.cat:
        cases = [c for c in cases if str(c["cat"])[:1] in args.cat]
    if args.list:
        for c in cases:
            print(f"{c['id']:50} {c['cat']:4} {c['expect']:9} {shlex.join(c['cmd'])}")
        print(f"{len(cases)} cases")
        return 0
    jobs = max(1, min(2, args.jobs))
    results = []
    t0 = time.monotonic()
    with cf.ThreadPoolExecutor(max_workers=jobs) as ex:
        futs = {ex.submit(run_case, c, stow, args.keep): c for c in cases}
        for i, fut in enumerate(cf.as_completed(futs), 1):
            r = fut.result()
            results.append(r)
            if args.verbose:
                print(f"[{i}/{len(cases)}] {r['outcome']:15} {r['id']}  {r['detail'][:150]}", flush=True)
    results.sort(key=lambda r: (str(r["cat"]), r["id"]))

    # Table
    table = {}
    for r in results:
        cat = CATEGORIES[str(r["cat"])[:1]]
        row = table.setdefault(cat, {"tried": 0})
        row["tried"] += 1
        row[r["outcome"]] = row.get(r["outcome"], 0) + 1
    cols = [o for o in OUTCOMES if any(o in row for row in table.values())] + sorted(
        {k for row in table.values() for k in row if k not in OUTCOMES and k != "tried"}
    )
    if "handled" not in cols:
        cols.insert(0, "handled")
    head = ["category", "tried"] + cols
    rows = [[cat, str(row["tried"])] + [str(row.get(o, 0)) for o in cols] for cat, row in sorted(table.items())]
    tot = ["total", str(len(results))] + [str(sum(1 for r in results if r["outcome"] == o)) for o in cols]
    widths = [max(len(x[i]) for x in [head] + rows + [tot]) for i in range(len(head))]
    fmt = lambda xs: "  ".join(x.ljust(w) if i == 0 else x.rjust(w) for i, (x, w) in enumerate(zip(xs, widths)))
    print()
    print(fmt(head))
    for row in rows:
        print(fmt(row))
    print(fmt(tot))
    print(f"\n{len(results)} cases in {time.monotonic() - t0:.1f} s against {stow}\n")

    failures = [r for r in results if r["outcome"] != "handled"]
    if failures:
        print(f"FAILURES ({len(failures)}):\n")
        for r in failures:
            c = r["case"]
            print(f"[{r['outcome']}] {r['id']}  (category {c['cat']}, expected {c['expect']})")
            print(f"    what happened: {r['detail']}")
            if c.get("why"):
                print(f"    a careful user expects: {c['why']}")
            if not args.no_repro:
                print(reproducer(r))
            print()
    if args.json_out:
        out = []
        for r in results:
            res = r.get("res") or {}
            out.append(dict(id=r["id"], cat=r["cat"], outcome=r["outcome"], detail=r["detail"],
                            argv=r["argv"], rc=res.get("rc"), elapsed=res.get("elapsed"),
                            maxrss_kb=res.get("maxrss_kb"), stderr=(res.get("stderr") or "")[:2000],
                            stdout=(res.get("stdout") or "")[:2000], why=r["case"].get("why")))
        Path(args.json_out).write_text(json.dumps(out, indent=1))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
