"""The rows of the furnace / Mitsuba 3 side-by-side table (issue 12), each the same
scene on both sides with its closed form, computed here independently of both.

Scene A, furnace sphere: radius 1, Le = 1, diffuse albedo rho inside:
    L = Le / (1 - rho) everywhere inside.
Scene B, disk light over a plane: a black disk light of radius 1, L = 1, at height 1
facing down, over a diffuse plane of albedo 0.5 (half size 1000):
    E(r) = pi L / 2 [1 - (h^2 + r^2 - R^2) / sqrt((h^2 + r^2 + R^2)^2 - 4 R^2 r^2)],
    L_o(r) = rho E(r) / pi  (0.25 at the centre);
a 1x1 pinhole camera of fov 90 at height 0.5 looking down sees the square
[-0.5, 0.5]^2 of the plane, uniformly (parallel planes): the mean of L_o over it.
"""

import math

PATH_FAMILY = ["path_bsdf", "path_nee", "path_nee_solid_angle", "path_mis_power"]
# `name@efficient`: the estimator with the roulette whose threshold each job's pilot
# chooses (`"survival": "efficient"`), its pilot's CPU time counted in its t(1e-3).
PARTICLE_FAMILY = ["particle_connect", "particle_mis_power", "particle_connect@efficient",
                   "particle_mis_power@efficient"]
VARIANTS = {"efficient": {"on": {"survival": "efficient"}}}


def split_variant(entry):
    """A family entry -> (furnace estimator name, its case's roulette or None)."""
    name, _, variant = entry.partition("@")
    return name, (VARIANTS[variant] if variant else None)


def irradiance_offaxis(r, R=1.0, h=1.0, L=1.0):
    """Irradiance under a Lambertian disk at horizontal distance r from its axis."""
    return math.pi * L / 2.0 * (1.0 - (h * h + r * r - R * R) / math.sqrt(
        (h * h + r * r + R * R) ** 2 - 4.0 * R * R * r * r))


def gauss_legendre(n):
    """Nodes and weights on [-1, 1] (Newton on the Legendre polynomial P_n)."""
    xs, ws = [], []
    for i in range(1, n + 1):
        x = math.cos(math.pi * (i - 0.25) / (n + 0.5))
        for _ in range(100):
            p0, p1 = 1.0, x
            for k in range(2, n + 1):
                p0, p1 = p1, ((2 * k - 1) * x * p1 - (k - 1) * p0) / k
            dp = n * (x * p1 - p0) / (x * x - 1.0)
            dx = p1 / dp
            x -= dx
            if abs(dx) < 1e-16:
                break
        xs.append(x)
        ws.append(2.0 / ((1.0 - x * x) * dp * dp))
    return xs, ws


def patch_radiance(a=0.5, rho=0.5, n=96):
    """Mean of L_o = rho E / pi over the square [-a, a]^2 (Gauss-Legendre, n x n)."""
    xs, ws = gauss_legendre(n)
    total = 0.0
    for x, wx in zip(xs, ws):
        for y, wy in zip(xs, ws):
            total += wx * wy * irradiance_offaxis(a * math.hypot(x, y))
    return rho / math.pi * total / 4.0


class Row:
    def __init__(self, name, scene, sensor, mi_integrator, family, expected, rho=None):
        self.name = name
        self.scene = scene            # "furnace" or "disk_plane"
        self.rho = rho
        self.sensor = sensor          # a sensor kind, below
        self.mi_integrator = mi_integrator
        self.family = family
        self.expected = expected

    def furnace_scene(self):
        if self.scene == "furnace":
            return {"furnace_sphere": {"radius": 1.0, "le": 1.0, "albedo": self.rho}}
        return {"plane_under_disk": {"radius": 1.0, "height": 1.0, "le": 1.0,
                                     "albedo": 0.5, "half_size": 1000.0}}

    def furnace_sensor(self):
        return {
            "radiance_meter_centre": {"radiance_meter": {
                "position": [0, 0, 0], "direction": [0, 0, 1]}},
            "camera_centre": {"pinhole": {
                "position": [0, 0, 0], "forward": [0, 0, 1], "up": [0, 1, 0],
                "fov_degrees": 90, "width": 1, "height": 1}},
            "radiance_meter_down": {"radiance_meter": {
                "position": [0, 0, 0.5], "direction": [0, 0, -1]}},
            "camera_down": {"pinhole": {
                "position": [0, 0, 0.5], "forward": [0, 0, -1], "up": [0, 1, 0],
                "fov_degrees": 90, "width": 1, "height": 1}},
        }[self.sensor]


def rows():
    patch = patch_radiance()
    centre = 0.5 / math.pi * irradiance_offaxis(0.0)
    return [
        Row("furnace sphere rho=0.5, radiance meter", "furnace",
            "radiance_meter_centre", "path", PATH_FAMILY, 1.0 / (1.0 - 0.5), rho=0.5),
        Row("furnace sphere rho=0.9, radiance meter", "furnace",
            "radiance_meter_centre", "path", PATH_FAMILY, 1.0 / (1.0 - 0.9), rho=0.9),
        Row("disk light over a plane, radiance meter", "disk_plane",
            "radiance_meter_down", "path", PATH_FAMILY, centre),
        Row("disk light over a plane, 1x1 camera", "disk_plane",
            "camera_down", "path", PATH_FAMILY, patch),
        Row("furnace sphere rho=0.5, 1x1 camera", "furnace",
            "camera_centre", "ptracer", PARTICLE_FAMILY, 1.0 / (1.0 - 0.5), rho=0.5),
        Row("disk light over a plane, 1x1 camera (light tracing)", "disk_plane",
            "camera_down", "ptracer", PARTICLE_FAMILY, patch),
    ]


def find(name):
    for r in rows():
        if r.name == name:
            return r
    raise SystemExit("unknown row %r; rows: %s" % (name, ", ".join(r.name for r in rows())))
