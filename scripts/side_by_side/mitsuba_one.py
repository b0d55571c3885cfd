"""One Mitsuba 3 measurement for scripts/side_by_side.py, in its own process (run with
the Python that has Mitsuba, e.g. target/mitsuba-venv/bin/python).

    python mitsuba_one.py ROW --seed S --tmin SECONDS [--variant llvm_ad_rgb]

ROW is a row name of rows.py. Prints one JSON object on stdout (Mitsuba's own output
goes to stderr). Method:
  * one thread (dr.set_thread_count(1)); every distinct chunk size is rendered once,
    untimed, first (JIT compilation or the kernel cache), and a warm-up chunk too;
  * a chunk is one mi.render(scene, spp, seed) of its own seed on a 1x1 film, at most
    2^16 samples (Mitsuba accumulates a pixel in float32);
  * timed chunks until their CPU time (getrusage(RUSAGE_SELF) of this process, user +
    system) reaches --tmin and at least 16 chunks: paths per CPU-second;
  * sigma per path: for `path`, the standard deviation of 2^18 per-path values
    replayed through sensor.sample_ray_differential + integrator.sample (the code
    mi.render runs), untimed; for `ptracer` (whose paths splat onto the film) from the
    spread of 256 untimed chunks of 2^12 paths, sqrt(spp) * std(chunk means) (its
    relative error about 1/sqrt(2 * 255) = 4 %).
"""

import argparse
import json
import math
import os
import resource
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import rows as R  # noqa: E402

# Dr.Jit's LLVM backend needs libLLVM >= 16 (15 aborts on llvm.maximum).
if not os.environ.get("DRJIT_LIBLLVM_PATH"):
    for cand in ("/usr/lib/x86_64-linux-gnu/libLLVM-19.so",
                 "/usr/lib/llvm-19/lib/libLLVM-19.so",
                 "/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1"):
        if os.path.exists(cand):
            os.environ["DRJIT_LIBLLVM_PATH"] = cand
            break

# stdout carries the one JSON line; anything Mitsuba writes to fd 1 goes to stderr.
OUT = os.fdopen(os.dup(1), "w", buffering=1)
os.dup2(2, 1)

import numpy as np  # noqa: E402
import drjit as dr  # noqa: E402
import mitsuba as mi  # noqa: E402

MAX_SPP = 1 << 16


def cpu():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def rgb(v):
    return {"type": "rgb", "value": [float(v)] * 3}


def film():
    return {"type": "hdrfilm", "width": 1, "height": 1,
            "rfilter": {"type": "box"}, "pixel_format": "rgb"}


def sensor(kind):
    T = mi.ScalarTransform4f
    s = {"film": film(), "sampler": {"type": "independent"}}
    if kind == "radiance_meter_centre":
        s.update(type="radiancemeter", origin=[0.0, 0.0, 0.0],
                 direction=[0.0, 0.0, 1.0])
    elif kind == "camera_centre":
        s.update(type="perspective", fov=90.0,
                 to_world=T().look_at(origin=[0, 0, 0], target=[0, 0, 1],
                                      up=[0, 1, 0]))
    elif kind == "radiance_meter_down":
        s.update(type="radiancemeter", origin=[0.0, 0.0, 0.5],
                 direction=[0.0, 0.0, -1.0])
    elif kind == "camera_down":
        s.update(type="perspective", fov=90.0,
                 to_world=T().look_at(origin=[0, 0, 0.5], target=[0, 0, 0],
                                      up=[0, 1, 0]))
    else:
        raise SystemExit("mitsuba_one: unknown sensor %r" % kind)
    return s


def scene_dict(row):
    T = mi.ScalarTransform4f
    d = {"type": "scene",
         "integrator": {"type": row.mi_integrator, "max_depth": -1, "rr_depth": 5},
         "sensor": sensor(row.sensor)}
    if row.scene == "furnace":
        # Sphere R = 1, normals inwards, diffuse rho inside, Le = 1: L = 1/(1 - rho).
        d["sphere"] = {"type": "sphere", "radius": 1.0, "flip_normals": True,
                       "bsdf": {"type": "diffuse", "reflectance": rgb(row.rho)},
                       "emitter": {"type": "area", "radiance": rgb(1.0)}}
    else:
        # Disk light R = 1, L = 1 at height 1 facing down, black; a 2000 x 2000
        # diffuse plane of reflectance 0.5 at z = 0.
        d["light"] = {"type": "disk",
                      "to_world": T().translate([0, 0, 1.0]) @ T().scale(1.0)
                      @ T().rotate([1, 0, 0], 180),
                      "bsdf": {"type": "diffuse", "reflectance": rgb(0.0)},
                      "emitter": {"type": "area", "radiance": rgb(1.0)}}
        d["plane"] = {"type": "rectangle", "to_world": T().scale(1000.0),
                      "bsdf": {"type": "diffuse", "reflectance": rgb(0.5)}}
    return d


def render_value(scene, spp, seed):
    img = mi.render(scene, spp=spp, seed=seed)
    return float(np.array(img, dtype=np.float64)[..., 0].mean())


def replay(scene, n, seed):
    """Per-path values of one wavefront of n paths (what mi.render splats)."""
    s = scene.sensors()[0]
    integ = scene.integrator()
    sampler = s.sampler().clone()
    sampler.seed(seed, n)
    pos = sampler.next_2d()
    ap = sampler.next_2d() if s.needs_aperture_sample() else mi.Point2f(0.5, 0.5)
    ray, w = s.sample_ray_differential(0.0, 0.0, pos, ap)
    spec, _, _ = integ.sample(scene, sampler, ray, None, True)
    return np.array((w * spec).x, dtype=np.float64)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("row")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--tmin", type=float, default=1.5)
    ap.add_argument("--variant", default="llvm_ad_rgb")
    ap.add_argument("--min-chunks", type=int, default=16)
    args = ap.parse_args()
    row = R.find(args.row)
    mi.set_log_level(mi.LogLevel.Error)
    dr.set_thread_count(1)
    mi.set_variant(args.variant)
    scene = mi.load_dict(scene_dict(row))
    seed = args.seed * 10_000_000
    render_value(scene, MAX_SPP, seed)  # compile (untimed)
    render_value(scene, MAX_SPP, seed + 1)  # warm-up (untimed)
    seed += 2
    means = []
    c0 = cpu()
    while True:
        means.append(render_value(scene, MAX_SPP, seed))
        seed += 1
        c = cpu() - c0
        if c >= args.tmin and len(means) >= args.min_chunks:
            break
    m = np.array(means)
    n = len(means) * MAX_SPP
    mean = float(m.mean())
    se = float(m.std(ddof=1)) / math.sqrt(len(m))
    sigma_chunks = float(m.std(ddof=1)) * math.sqrt(MAX_SPP)
    rec = {"tool": "mitsuba", "row": row.name, "variant": args.variant,
           "version": mi.__version__, "threads": dr.thread_count(),
           "integrator": row.mi_integrator, "expected": row.expected,
           "samples": n, "chunks": len(means), "spp_per_chunk": MAX_SPP,
           "estimate": mean, "std_error": se,
           "z": (mean - row.expected) / se if se > 0 else None,
           "cpu_s": c, "paths_per_cpu_s": n / c, "sigma_chunks": sigma_chunks}
    if row.mi_integrator == "path":
        v = replay(scene, 1 << 18, args.seed * 10_000_000 + 9_000_000)
        rec.update(sigma=float(v.std(ddof=1)), replay_mean=float(v.mean()),
                   sigma_source="replay of 2^18 paths")
    else:
        # A light tracer splats onto the film: sigma from the spread of many small
        # chunks (untimed; the per-path variance does not depend on the chunk size).
        spp, k = 1 << 12, 256
        small = np.array([render_value(scene, spp, args.seed * 10_000_000 + 8_000_000 + i)
                          for i in range(k)])
        rec.update(sigma=float(small.std(ddof=1)) * math.sqrt(spp),
                   sigma_source="%d chunk means of %d paths" % (k, spp))
    OUT.write(json.dumps(rec) + "\n")


if __name__ == "__main__":
    main()
