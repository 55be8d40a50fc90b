#!/usr/bin/env python3
"""Writes examples/heap.json: 300 spheres on a jittered lattice inside a PVC tube on a floor; the tube
lifts at 0.1 m/s and the spheres slump into a small heap. Seeded, so the file is reproducible."""
import json
import math
import random

SEED = 7
rng = random.Random(SEED)
tube_radius, tube_height = 0.05, 0.3
r_min, r_max = 0.006, 0.009
spacing = 2 * r_max * 1.05
particles = []
z = r_max + 0.002
while len(particles) < 300:
    n = int((tube_radius - r_max) / spacing)
    for ix in range(-n, n + 1):
        for iy in range(-n, n + 1):
            x, y = ix * spacing, iy * spacing
            if math.hypot(x, y) > tube_radius - r_max - 0.001 or len(particles) >= 300:
                continue
            r = rng.uniform(r_min, r_max)
            slack = 0.5 * spacing - r
            particles.append({"material": "ballast", "radius": round(r, 6),
                              "position": [round(x + rng.uniform(-slack, slack) * 0.9, 6),
                                           round(y + rng.uniform(-slack, slack) * 0.9, 6), round(z, 6)]})
    z += spacing

scene = {
    "seed": SEED,
    "gravity": [0, 0, -9.81],
    "materials": {"ballast": {"density": 2600, "youngs_modulus": 5.45e8, "poisson_ratio": 0.24},
                  "floor": {"density": 2600, "youngs_modulus": 5.45e8, "poisson_ratio": 0.24},
                  "pvc": {"density": 1400, "youngs_modulus": 3.0e8, "poisson_ratio": 0.38}},
    "interactions": [
        {"materials": ["ballast", "ballast"], "restitution": 0.72, "static_friction": 0.56,
         "rolling_friction": 0.27, "rolling_model": "cdt"},
        {"materials": ["ballast", "floor"], "restitution": 0.72, "static_friction": 0.52,
         "rolling_friction": 0.27, "rolling_model": "cdt"},
        {"materials": ["ballast", "pvc"], "restitution": 0.72, "static_friction": 0.0,
         "rolling_friction": 0.0, "rolling_model": "none"}],
    "particles": particles,
    "walls": [{"type": "plane", "material": "floor", "point": [0, 0, 0], "normal": [0, 0, 1]},
              {"type": "cylinder", "material": "pvc", "base": [0, 0, 0], "axis": [0, 0, 1],
               "radius": tube_radius, "height": tube_height, "velocity": [0, 0, 0.1]}],
    "domain": {"min": [-0.5, -0.5, -0.01], "max": [0.5, 0.5, 1.0], "max_lost_fraction": 0.05},
    "time": {"duration": 3.0, "time_step": "auto", "rayleigh_fraction": 0.2, "output_interval": 0.05},
    "threads": 2,
}
with open("examples/heap.json", "w") as f:
    json.dump(scene, f, indent=1)
print(f"wrote examples/heap.json with {len(particles)} spheres")
