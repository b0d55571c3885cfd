"""Mitsuba 3 behind `furnace external --renderer mitsuba3`: renders the scenes that
`furnace export --to mitsuba3` writes, in chunks with given seeds, and answers with each
chunk's pixel values. One process serves a whole run (Mitsuba is imported and each scene
loaded once), so that the cost of a chunk is the rendering.

Protocol: one JSON object per line on stdin, one answer per line on stdout.
  {"op": "hello"}                                   -> versions and variants
  {"op": "load", "scene": PATH.py, "variant": V,
   "integrator": {...}}                             -> {"ok": true, "pixels": [w, h]}
  {"op": "render", "spp": N, "seeds": [s, ...]}     -> {"values": [[pixel, ...], ...],
                                                        "seconds": wall time of all}
  {"op": "load_xml", "scene": PATH.xml, "variant": V, "spp": N, "seed": S}
                                                    -> {"values": [pixel, ...]} (the XML
                                                       file's own integrator, one chunk)
Any failure answers {"error": "..."}; a non-finite value is sent as the string "nan",
"inf" or "-inf" (JSON has no such numbers). A pixel's value is its R channel: the
exported scenes are grey, so R = G = B. Mitsuba's own log goes to stderr.
"""

import json
import math
import os
import re
import subprocess
import sys
import time


def newest_libllvm():
    """The newest libLLVM >= 16 the dynamic loader knows, for Dr.Jit's LLVM backend
    (with libLLVM 15, Dr.Jit 1.5 aborts on its first kernel)."""
    try:
        listing = subprocess.run(["ldconfig", "-p"], capture_output=True, text=True,
                                 timeout=20).stdout
    except Exception:
        return None
    best = None
    for line in listing.splitlines():
        # libLLVM-19.so.1 (Debian's versioned name) or libLLVM.so.19.1
        m = re.match(r"\s*libLLVM(?:-(\d+)|\.so\.(\d+))\S*\s.*=>\s*(\S+)", line)
        if not m:
            continue
        version = int(m.group(1) or m.group(2))
        if version >= 16 and (best is None or version > best[0]):
            best = (version, m.group(3))
    return best[1] if best else None


if not os.environ.get("DRJIT_LIBLLVM_PATH"):
    found = newest_libllvm()
    if found:
        os.environ["DRJIT_LIBLLVM_PATH"] = found

# Answers go to the original stdout; whatever Mitsuba's C++ side prints on fd 1 (the
# scalar ptracer draws a progress bar) goes to stderr.
sys.stdout.flush()
ANSWERS = os.fdopen(os.dup(1), "w", buffering=1)
os.dup2(2, 1)

import numpy as np  # noqa: E402
import drjit as dr  # noqa: E402
import mitsuba as mi  # noqa: E402


def answer(obj):
    ANSWERS.write(json.dumps(obj) + "\n")
    ANSWERS.flush()


def number(v):
    v = float(v)
    if math.isfinite(v):
        return v
    return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf")


def pixels(image):
    """Row-major pixel values (rows top to bottom), channel R, in float64."""
    a = np.array(image, dtype=np.float64)
    if a.ndim == 3:
        a = a[..., 0]
    return [number(v) for v in a.reshape(-1)]


def module(path):
    scope = {"__name__": "furnace_scene", "__file__": path}
    with open(path, encoding="utf-8") as f:
        exec(compile(f.read(), path, "exec"), scope)
    return scope


class Driver:
    def __init__(self):
        self.scene = None

    def hello(self, _req):
        llvm = None
        try:
            llvm = ".".join(str(x) for x in dr.detail.llvm_version())
        except Exception:
            pass
        return {"mitsuba": mi.__version__, "drjit": dr.__version__,
                "variants": list(mi.variants()), "python": sys.version.split()[0],
                "libllvm": os.environ.get("DRJIT_LIBLLVM_PATH"), "llvm": llvm}

    def load(self, req):
        mi.set_variant(req["variant"])
        mi.set_log_level(mi.LogLevel.Error)
        d = module(req["scene"])["scene"](integrator=req["integrator"], spp=1)
        self.scene = mi.load_dict(d)
        size = self.scene.sensors()[0].film().size()
        return {"ok": True, "pixels": [int(size[0]), int(size[1])]}

    def render(self, req):
        if self.scene is None:
            raise RuntimeError("render before load")
        start = time.perf_counter()
        values = [pixels(mi.render(self.scene, spp=int(req["spp"]), seed=int(s)))
                  for s in req["seeds"]]
        return {"values": values, "seconds": time.perf_counter() - start}

    def load_xml(self, req):
        mi.set_variant(req["variant"])
        mi.set_log_level(mi.LogLevel.Error)
        scene = mi.load_file(req["scene"], spp=str(int(req["spp"])))
        return {"values": pixels(mi.render(scene, spp=int(req["spp"]),
                                           seed=int(req["seed"])))}


def main():
    driver = Driver()
    for line in sys.stdin:
        line = line.strip()
        if not line:
            continue
        try:
            req = json.loads(line)
            op = req.get("op")
            if op not in ("hello", "load", "render", "load_xml"):
                raise ValueError("unknown op %r" % op)
            answer(getattr(driver, op)(req))
        except Exception as e:  # every failure is an answer, never a silent exit
            answer({"error": "%s: %s" % (type(e).__name__, e)})


if __name__ == "__main__":
    main()
