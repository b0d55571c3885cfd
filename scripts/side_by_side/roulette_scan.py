#!/usr/bin/env python3
"""Efficiency of Russian-roulette rules, each against the first, in one furnace run.

    python3 scripts/side_by_side/roulette_scan.py BIN RULES [SAMPLES] [REPS] [FAMILY]

RULES is a JSON object {label: suite `roulette` value, or null for the default}, e.g.
    '{"old": {"on": {"start_depth": 3, "survival": "throughput"}}, "new default": null}'
Every rule runs path_bsdf, path_nee and path_mis_power in the furnace sphere (rho = 0.5,
0.9; radiance meter at the centre) and under the disk light over a plane (radiance meter
at height 0.5 looking down), SAMPLES samples (default 300000), one thread, REPS times
(default 2), all cases of one rep in one suite, the rules interleaved. Printed per scene,
estimator and rule: sigma per path, CPU ns per path (report.json `time_per_sample`), the
efficiency 1/(sigma^2 t) relative to the first rule per rep, and the verdicts.

FAMILY `particle` runs particle_connect, particle_mis_power and particle_mis_balance
instead, each scene seen by a 1x1 pinhole camera of fov 90 (at the centre looking +z;
at height 0.5 looking down) and by an irradiance meter (the whole furnace sphere; a disk
of radius 0.2 at the plane's centre): light tracing's connections reach every point of
the whole-sphere meter but only a sixth of the sphere through the camera.
"""
import json
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
WORK = os.path.join(ROOT, "target", "side_by_side", "roulette_scan")

binary = sys.argv[1]
rules = json.loads(sys.argv[2])
n = int(sys.argv[3]) if len(sys.argv) > 3 else 300000
reps = int(sys.argv[4]) if len(sys.argv) > 4 else 2
family = sys.argv[5] if len(sys.argv) > 5 else "path"
if family not in ("path", "particle"):
    sys.exit("FAMILY must be `path` or `particle`, not %r" % family)
furnace_05 = {"furnace_sphere": {"radius": 1.0, "le": 1.0, "albedo": 0.5}}
furnace_09 = {"furnace_sphere": {"radius": 1.0, "le": 1.0, "albedo": 0.9}}
disk_plane = {"plane_under_disk": {"radius": 1.0, "height": 1.0, "le": 1.0, "albedo": 0.5,
                                   "half_size": 1000.0}}


def camera(z, forward):
    return {"pinhole": {"position": [0, 0, z], "forward": [0, 0, forward], "up": [0, 1, 0],
                        "fov_degrees": 90, "width": 1, "height": 1}}


whole_sphere = {"irradiance_meter": {"primitive": 0, "region": "whole"}}
plane_disk = {"irradiance_meter": {"primitive": 0, "region": {"disk": {
    "center": [0, 0, 0], "normal": [0, 0, 1], "radius": 0.2}}}}
particle_scenes = {
    "fz05 camera": (furnace_05, camera(0, 1)),
    "fz09 camera": (furnace_09, camera(0, 1)),
    "disk camera": (disk_plane, camera(0.5, -1)),
    "fz05 meter": (furnace_05, whole_sphere),
    "fz09 meter": (furnace_09, whole_sphere),
    "disk meter": (disk_plane, plane_disk),
}
estimators = {"path": ["path_bsdf", "path_nee", "path_mis_power"],
              "particle": ["particle_connect", "particle_mis_power", "particle_mis_balance"]}[family]
radiance_centre = {"radiance_meter": {"position": [0, 0, 0], "direction": [0, 0, 1]}}
radiance_down = {"radiance_meter": {"position": [0, 0, 0.5], "direction": [0, 0, -1]}}
scenes = particle_scenes if family == "particle" else {
    "fz05": (furnace_05, radiance_centre),
    "fz09": (furnace_09, radiance_centre),
    "disk": (disk_plane, radiance_down),
}
cases = []
for rep in range(reps):
    for sname, (sc, se) in scenes.items():
        for rname, r in rules.items():
            c = {"name": "%s|%s|%d" % (sname, rname, rep), "scene": sc, "sensors": [se],
                 "estimators": estimators,
                 "budget": {"samples": n}, "alpha": 1e-4}
            if r is not None:
                c["roulette"] = r
            cases.append(c)
os.makedirs(WORK, exist_ok=True)
suite = os.path.join(WORK, "scan.json")
json.dump({"name": "roulette_scan", "seed": 7, "cases": cases}, open(suite, "w"))
subprocess.run([binary, "run", suite, "--threads", "1", "--out", os.path.join(WORK, "out")],
               stdout=subprocess.DEVNULL)
rep = json.load(open(os.path.join(WORK, "out", "report.json")))
agg = {}
for j in rep["cases"]:
    s, r, _ = j["case"].split("|")
    agg.setdefault((s, j["estimator"], r), []).append(
        (j["variance"], j["time_per_sample"], j["verdict"]))
base = list(rules)[0]
print("| scene | estimator | rule | σ/path | CPU ns/path | efficiency vs %s (per rep) "
      "| verdicts |\n|---|---|---|---|---|---|---|" % base)
for (s, e, r), v in agg.items():
    b = agg[(s, e, base)]
    eff = [(bv * bt) / (vv * vt) for (vv, vt, _), (bv, bt, _) in zip(v, b)]
    print("| %s | %s | %s | %.3f | %.0f | %s | %s |" % (
        s, e, r, math.sqrt(sum(x[0] for x in v) / len(v)),
        1e9 * sum(x[1] for x in v) / len(v), " ".join("%.2f" % x for x in eff),
        ",".join(x[2] for x in v)))
