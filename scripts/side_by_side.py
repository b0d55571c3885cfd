#!/usr/bin/env python3
"""furnace beside Mitsuba 3 on the scenes of issue 12, one thread each, CPU time.

    cargo build --release && scripts/mitsuba_venv.sh >/dev/null
    python3 scripts/side_by_side.py [--reps 1] [--tmin 1.5] [--rows SUBSTR]...
        [--bin target/release/furnace] [--python target/mitsuba-venv/bin/python]
        [--variant llvm_ad_rgb] [--sampler sobol] [--roulette JSON]
        [--json results.jsonl]

For each row (scripts/side_by_side/rows.py: the furnace sphere at rho = 0.5 and 0.9 and
the disk light over a plane, radiance meter and 1x1 camera, against Mitsuba's `path`,
NEE + MIS, roulette from depth 5; the furnace sphere and the plane seen by a 1x1 camera
against Mitsuba's `ptracer`) and each repetition, furnace runs first, then Mitsuba, each
in its own process, one thread:

  furnace  the release binary on a one-case-per-estimator suite (written under
           target/side_by_side/): a pilot of 2^14 samples per estimator sizes a run of
           about --tmin CPU-seconds per estimator; sigma = sqrt(report.json
           `variance`), the rate = 1 / `time_per_sample` (CPU time of the sampling
           thread, CLOCK_THREAD_CPUTIME_ID); the process's rusage is shown beside it.
  Mitsuba  scripts/side_by_side/mitsuba_one.py under --python: chunks of 2^16 samples
           until --tmin CPU-seconds (rusage of that process, compilation excluded);
           sigma from 2^18 replayed paths (`path`) or 256 chunks of 2^12 (`ptracer`).

Both sides' closed forms come from rows.py, and furnace's own (report.json `expected`)
must agree with them to 1e-9. Printed per row and estimator: sigma per path furnace vs
Mitsuba, the rate ratio furnace/Mitsuba, t(1e-3) = (sigma / (1e-3 I))^2 / rate for
each and their ratio (below 1: furnace reaches a relative standard error of 1e-3 sooner);
the best furnace estimator of the row is marked. With --reps > 1 each figure is the
median over the repetitions of the figure (ratios taken within a repetition).

--roulette '{"on": {"start_depth": 3, "survival": "throughput"}}' runs furnace with that
roulette instead of its default (e.g. the rule before the default changed);
--roulette '{"on": {"survival": "efficient"}}' lets each job's pilot choose the threshold,
and furnace's t(1e-3) then includes that pilot's CPU time (report.json
`tuning_seconds`), which a job pays once. A family entry `name@efficient` (rows.py: the
light-tracing family has them) runs that estimator with that roulette whatever --roulette
says, its pilot counted the same way.
--sampler sobol puts `"sampler": "sobol"` on every furnace case (randomized quasi-Monte
Carlo): furnace's t(1e-3) is then read off its convergence curve (see furnace_side_rqmc),
not computed from a per-sample σ, which says nothing of an RQMC error.

Exit status: 0 done; 1 a measurement failed; 2 bad arguments or no furnace binary; 3
Mitsuba 3 is not installed (or its LLVM variant cannot start).
"""

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(HERE, "side_by_side"))
import rows as R  # noqa: E402

WORK = os.path.join(ROOT, "target", "side_by_side")
PILOT = 1 << 14
EPS = 1e-3
# Replicas of an RQMC case: the interval is Student's t over their means (R − 1 dof).
RQMC_REPLICAS = 16
# An RQMC run: 2^16 samples per replica (one Sobol block) in batches of 64, so the curve
# has points from 64 to 65 536 samples per replica.
RQMC_PER_REPLICA = 1 << 16
RQMC_BATCH = 64


def die(code, msg):
    print("side_by_side: " + msg, file=sys.stderr)
    sys.exit(code)


def llvm_env():
    """The environment for Mitsuba: Dr.Jit pointed at a libLLVM >= 16. Left to itself it
    loads the first libLLVM it finds, and with LLVM 14 or 15 its kernels fail to compile
    ("LLVM ERROR: Cannot select ... fmaximum") in the middle of a render."""
    env = dict(os.environ)
    if not env.get("DRJIT_LIBLLVM_PATH"):
        for major in range(21, 15, -1):
            for cand in ("/usr/lib/x86_64-linux-gnu/libLLVM-%d.so" % major,
                         "/usr/lib/llvm-%d/lib/libLLVM-%d.so" % (major, major),
                         "/usr/lib/llvm-%d/lib/libLLVM.so" % major):
                if os.path.exists(cand):
                    env["DRJIT_LIBLLVM_PATH"] = cand
                    return env
        die(3, "no libLLVM >= 16 found (Mitsuba's LLVM variants fail to compile their "
               "kernels with LLVM 14 or 15): apt-get install libllvm19, or set "
               "DRJIT_LIBLLVM_PATH to one.")
    return env


def check_mitsuba(python, variant):
    if not (os.path.isfile(python) and os.access(python, os.X_OK)):
        die(3, "Mitsuba 3 is not installed: no Python at %s. Install it with "
               "scripts/mitsuba_venv.sh (needs python3 with venv and pip, and PyPI), "
               "or point --python (or FURNACE_PYTHON) at a Python with mitsuba==3.9.1 "
               "and numpy." % python)
    code = ("import mitsuba as mi, numpy; mi.set_variant(%r); "
            "print(mi.__version__)" % variant)
    p = subprocess.run([python, "-c", code], capture_output=True, text=True,
                       env=llvm_env())
    if p.returncode != 0:
        die(3, "Mitsuba 3 is not usable from %s (variant %s):\n%s\nInstall it with "
               "scripts/mitsuba_venv.sh; the LLVM variants need libLLVM >= 16 "
               "(apt-get install libllvm19; DRJIT_LIBLLVM_PATH points Dr.Jit at it)."
            % (python, variant, p.stderr.strip()[-1500:]))
    return p.stdout.strip()


def run_furnace(binary, row, budgets, seed, sampler, roulette, tag, batch_size=None):
    """One furnace process on a suite of one case per estimator; -> (jobs, rusage CPU)."""
    d = os.path.join(WORK, tag)
    os.makedirs(d, exist_ok=True)
    cases = []
    for est, n in budgets.items():
        name, variant = R.split_variant(est)
        c = {"name": est, "scene": row.furnace_scene(),
             "sensors": [row.furnace_sensor()], "estimators": [name],
             "budget": n if isinstance(n, dict) else {"samples": n}, "alpha": 1e-4}
        if sampler:
            c["sampler"] = sampler
            c["replicas"] = RQMC_REPLICAS
        if batch_size:
            c["batch_size"] = batch_size
        if variant is not None:
            c["roulette"] = variant
        elif roulette is not None:
            c["roulette"] = roulette
        cases.append(c)
    suite = os.path.join(d, "suite.json")
    with open(suite, "w") as f:
        json.dump({"name": "side_by_side", "seed": seed, "cases": cases}, f, indent=1)
    out = os.path.join(d, "out")
    log = open(os.path.join(d, "log.txt"), "w")
    argv = [binary, "run", suite, "--threads", "1", "--seed", str(seed), "--out", out]
    p = subprocess.Popen(argv, stdout=log, stderr=log)
    _, status, ru = os.wait4(p.pid, 0)
    code = os.waitstatus_to_exitcode(status)
    rpath = os.path.join(out, "report.json")
    if code == 2 or not os.path.exists(rpath):
        with open(os.path.join(d, "log.txt")) as f:
            die(1, "furnace exited %d on %s:\n%s" % (code, suite, f.read()[-2000:]))
    with open(rpath) as f:
        rep = json.load(f)
    jobs = {j["case"]: j for j in rep["cases"]}
    return jobs, ru.ru_utime + ru.ru_stime


def furnace_side_rqmc(binary, row, seed, roulette, tag):
    """Under RQMC the per-sample σ says nothing of the error (the samples of a replica are
    not independent), so t(1e-3) is read off the convergence curve: batches of
    `RQMC_BATCH` samples, the curve's points at 1, 2, 4, … batches per replica give the
    RMSE of one replica's estimate over the `RQMC_REPLICAS` replicas (against the closed
    form) and its CPU time; the pooled estimate's relative error is that RMSE over √R, and
    t(1e-3) the CPU time of all R replicas where it first reaches 1e-3 (interpolated in
    log–log between curve points; an upper bound when the first point is already below)."""
    budget = {"samples": RQMC_REPLICAS * RQMC_PER_REPLICA}
    jobs, _ = run_furnace(binary, row, {e: budget for e in row.family}, seed, "sobol",
                          roulette, tag, batch_size=RQMC_BATCH)
    out = {}
    for e, j in jobs.items():
        if j["verdict"] == "not_applicable" or not j.get("std_error"):
            continue
        exp = j["expected"]
        r = j["replicas"]
        pts = [(p["seconds"] * r, p["relative_rmse"] / math.sqrt(r), p["samples"] * r)
               for p in j["curve"] if p.get("relative_rmse")]
        t, bound = None, False
        for k, (sec, err, _) in enumerate(pts):
            if err <= EPS:
                if k == 0:
                    t, bound = sec, True
                else:
                    (s0, e0, _), (s1, e1) = pts[k - 1], (sec, err)
                    f = math.log(e0 / EPS) / math.log(e0 / e1) if e0 > e1 else 1.0
                    t = math.exp(math.log(s0) + f * (math.log(s1) - math.log(s0)))
                break
        # The per-sample σ a pseudo-random run would need for this run's error.
        sigma = j["std_error"] * math.sqrt(j["samples"])
        out[e] = {"sigma": sigma, "rate": 1.0 / j["time_per_sample"],
                  "samples": j["samples"], "estimate": j["estimate"],
                  "std_error": j["std_error"], "verdict": j["verdict"],
                  "rse": j["std_error"] / abs(exp), "t3": t, "t3_upper_bound": bound,
                  "slope": (j.get("convergence") or {}).get("slope"),
                  "tuning_seconds": j.get("tuning_seconds"),
                  "z": (j["estimate"] - exp) / j["std_error"]}
    return out


def furnace_side(binary, row, seed, tmin, sampler, roulette, tag):
    if sampler == "sobol":
        return furnace_side_rqmc(binary, row, seed, roulette, tag)
    pilot, _ = run_furnace(binary, row, {e: PILOT for e in row.family}, seed, sampler,
                           roulette, tag + "-pilot")
    budgets = {}
    for e in row.family:
        j = pilot.get(e)
        if j is None or j["verdict"] == "not_applicable" or not j.get("time_per_sample"):
            continue
        n = int(tmin / j["time_per_sample"])
        budgets[e] = max(1 << 16, (n + (1 << 15) - 1) >> 15 << 15)
    if not budgets:
        return {}
    jobs, cpu = run_furnace(binary, row, budgets, seed + 1000, sampler, roulette, tag)
    total = sum(budgets.values())
    out = {}
    for e, j in jobs.items():
        exp = j["expected"]
        if abs(exp - row.expected) > 1e-9 * abs(row.expected):
            die(1, "closed forms disagree on %s: furnace %r, rows.py %r"
                % (row.name, exp, row.expected))
        out[e] = {"sigma": math.sqrt(j["variance"]), "rate": 1.0 / j["time_per_sample"],
                  "samples": j["samples"], "estimate": j["estimate"],
                  "std_error": j["std_error"], "verdict": j["verdict"],
                  "z": (j["estimate"] - exp) / j["std_error"] if j["std_error"] else None,
                  "tuning_seconds": j.get("tuning_seconds"),
                  "process_cpu_per_sample": cpu / total}
    return out


def mitsuba_side(python, row, seed, tmin, variant):
    argv = [python, os.path.join(HERE, "side_by_side", "mitsuba_one.py"), row.name,
            "--seed", str(seed), "--tmin", str(tmin), "--variant", variant]
    p = subprocess.run(argv, capture_output=True, text=True, env=llvm_env())
    lines = [x for x in p.stdout.splitlines() if x.startswith("{")]
    if p.returncode != 0 or not lines:
        die(1, "Mitsuba failed on %s:\n%s" % (row.name, p.stderr[-2000:]))
    rec = json.loads(lines[-1])
    if abs(rec["expected"] - row.expected) > 1e-9 * abs(row.expected):
        die(1, "closed forms disagree on %s" % row.name)
    return rec


def t3(sigma, expected, rate):
    return (sigma / (EPS * abs(expected))) ** 2 / rate


def furnace_t3(f, row):
    """t(1e-3) of a furnace measurement: measured directly under RQMC, from σ and the
    rate otherwise; plus the one-off CPU time of the pilot that tuned the estimator for
    the job (`"survival": "efficient"` roulette), which a job pays once."""
    pilot = f.get("tuning_seconds") or 0.0
    if "rse" in f:
        return None if f["t3"] is None else f["t3"] + pilot
    return t3(f["sigma"], row.expected, f["rate"]) + pilot


def fmt(x, d=3):
    if x is None:
        return "–"
    return "%.*g" % (d, x)


def fmt_t(s):
    if s is None:
        return "–"
    if s < 1:
        return "%.0f ms" % (s * 1e3)
    if s < 120:
        return "%.1f s" % s
    return "%.0f min" % (s / 60)


def median(xs):
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else None


def table(results, variant):
    """Markdown: one line per row and furnace estimator (medians over repetitions)."""
    lines = ["| scene | furnace estimator ↔ Mitsuba %s | σ/path furnace | σ/path Mitsuba "
             "| paths/CPU-s furnace | paths/CPU-s Mitsuba | rate ratio F/M | t(1e-3) furnace "
             "| t(1e-3) Mitsuba | t(1e-3) ratio F/M | furnace z / Mitsuba z |" % variant,
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    best = {}
    for row in R.rows():
        reps = [r for r in results if r["row"] == row.name]
        if not reps:
            continue
        cells = {}
        for e in row.family:
            got = [(r["furnace"][e], r["mitsuba"]) for r in reps if e in r["furnace"]]
            if not got:
                continue
            sf = median([f["sigma"] for f, _ in got])
            sm = median([m["sigma"] for _, m in got])
            rf = median([f["rate"] for f, _ in got])
            rm = median([m["paths_per_cpu_s"] for _, m in got])
            tfs = [furnace_t3(f, row) for f, _ in got]
            tms = [t3(m["sigma"], row.expected, m["paths_per_cpu_s"]) for _, m in got]
            tf, tm = median(tfs), median(tms)
            rr = median([f["rate"] / m["paths_per_cpu_s"] for f, m in got])
            tr = median([a / b for a, b in zip(tfs, tms) if a is not None])
            zs = "/".join("%+.1f" % f["z"] if f["z"] is not None else "–" for f, _ in got)
            zm = "/".join("%+.1f" % m["z"] if m.get("z") is not None else "–"
                          for _, m in got)
            cells[e] = (sf, sm, rf, rm, rr, tf, tm, tr, zs, zm)
        if not cells:
            continue
        b = min(cells, key=lambda e: math.inf if cells[e][7] is None else cells[e][7])
        best[row.name] = (b, cells[b][7])
        for e, (sf, sm, rf, rm, rr, tf, tm, tr, zs, zm) in cells.items():
            mark = " **best**" if e == b else ""
            lines.append("| %s | %s%s ↔ %s | %s | %s | %s | %s | %s | %s | %s | %s | %s / %s |" % (
                row.name, e, mark, row.mi_integrator, fmt(sf), fmt(sm), fmt(rf), fmt(rm),
                fmt(rr, 2), fmt_t(tf), fmt_t(tm), fmt(tr, 2), zs, zm))
    lines.append("")
    lines.append("Best furnace estimator per row (t(1e-3) ratio furnace/Mitsuba): " + "; ".join(
        "%s: %s %s" % (k, e, fmt(t, 2)) for k, (e, t) in best.items()))
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--reps", type=int, default=1)
    ap.add_argument("--tmin", type=float, default=1.5,
                    help="CPU-seconds per measured run (each furnace estimator, Mitsuba)")
    ap.add_argument("--rows", action="append", default=[],
                    help="run the rows whose name contains this (repeatable)")
    ap.add_argument("--bin", default=os.path.join(ROOT, "target", "release", "furnace"))
    ap.add_argument("--python", default=os.environ.get(
        "FURNACE_PYTHON", os.path.join(ROOT, "target", "mitsuba-venv", "bin", "python")))
    ap.add_argument("--variant", default="llvm_ad_rgb")
    ap.add_argument("--sampler", default=None,
                    help="furnace case option `sampler` (e.g. sobol: RQMC)")
    ap.add_argument("--roulette", default=None, type=json.loads,
                    help="furnace case option `roulette` as JSON (default: furnace's own)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--json", default=None, help="append the raw records to this file")
    args = ap.parse_args()
    if args.reps < 1 or args.tmin <= 0:
        die(2, "--reps must be >= 1 and --tmin > 0")
    if not (os.path.isfile(args.bin) and os.access(args.bin, os.X_OK)):
        die(2, "no furnace binary at %s: run `cargo build --release` first" % args.bin)
    wanted = args.rows
    todo = [r for r in R.rows() if not wanted or any(w in r.name for w in wanted)]
    if not todo:
        die(2, "no row matches --rows %r" % args.rows)
    version = check_mitsuba(args.python, args.variant)
    fz_version = subprocess.run([args.bin, "--version"], capture_output=True,
                                text=True).stdout.strip()
    print("side_by_side: %s vs Mitsuba %s %s; %s; load %s" % (
        fz_version, version, args.variant, time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
        "%.1f %.1f %.1f" % os.getloadavg()), file=sys.stderr)
    results = []
    jf = open(args.json, "a") if args.json else None
    for rep in range(args.reps):
        for row in todo:
            seed = args.seed + rep
            tag = "%s-rep%d" % ("".join(c if c.isalnum() else "_" for c in row.name), rep)
            f = furnace_side(args.bin, row, seed, args.tmin, args.sampler, args.roulette,
                             tag)
            m = mitsuba_side(args.python, row, seed, args.tmin, args.variant)
            rec = {"row": row.name, "rep": rep, "furnace": f, "mitsuba": m,
                   "loadavg": os.getloadavg(), "time": time.time()}
            results.append(rec)
            if jf:
                jf.write(json.dumps(rec) + "\n")
                jf.flush()
            print("[rep %d] %s: furnace %s | Mitsuba σ %.3g, %.3g paths/CPU-s" % (
                rep, row.name, ", ".join("%s σ %.3g %.3g/s" % (e, v["sigma"], v["rate"])
                                         for e, v in f.items()),
                m["sigma"], m["paths_per_cpu_s"]), file=sys.stderr, flush=True)
    print(table(results, args.variant))
    bad = [(r["row"], e) for r in results for e, v in r["furnace"].items()
           if v["verdict"] == "fail"]
    if bad:
        print("\nfurnace FAILED its own gate on: %s" % bad)
    return 0


if __name__ == "__main__":
    sys.exit(main())
