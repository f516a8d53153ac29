#!/usr/bin/env python3
# The hazard suite's real-terrain point rule (scenarios/hazards.lua): candidate points on a grid
# >= 4 m inside the extent, kept where every terrain triangle touching the square around them is
# under 15 deg (the square is widened by one raster pixel, so the samples just outside it, whose
# triangles reach into it, count); the kept point nearest each corner of a square inset to 60 % of
# the half size is that corner. Prints the points; writes nothing.
#   python3 scripts/hazard_points.py [path/to/hapsim]
import json, math, os, subprocess, sys
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
H = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build/apps/hapsim")
A = os.path.join(ROOT, "assets/terrain") + "/"
terrains = {  # args, half size, pixel, grid step, half square
  "marsyard2022": ([A + "marsyard2022.tif"], 24.9, 0.195, 4.0, 0.6),
  "vertibench1": ([A + "vertibench_1.bmp", "--size", "64.5,64.5", "--height-range", "0,16"], 32.25, 0.504, 4.0, 0.6),
  "vertibench3": ([A + "vertibench_3.bmp", "--size", "64.5,64.5", "--height-range", "0,9.6"], 32.25, 0.504, 4.0, 0.6),
  "vertibench5": ([A + "vertibench_5.bmp", "--size", "64.5,64.5", "--height-range", "0,4.8"], 32.25, 0.504, 4.0, 0.6),
  "moon": ([A + "moon_dem.tif"], 38.8, 2.427, 8.0, 2.5),
}
for name, (args, half, px, grid, hs) in terrains.items():
    ok = []
    lim = half - 4.0
    n = int(lim // grid)
    for i in range(-n, n + 1):
        for j in range(-n, n + 1):
            x, y = grid * i, grid * j
            w = hs + px
            r = subprocess.run([H, "terrain", "info"] + args + ["--region", f"{x-w},{y-w},{x+w},{y+w}", "--resample", "0.1", "--json"], capture_output=True, text=True)
            if r.returncode != 0: continue
            d = json.loads(r.stdout)
            if d["slope_max_deg"] < 15: ok.append((x, y))
    a = 0.6 * half
    pattern = {"c1": (-a, -a), "c2": (a, a), "c3": (-a, a), "c4": (a, -a)}
    pick = {k: (min(ok, key=lambda q: (math.hypot(q[0]-p[0], q[1]-p[1]), q[0], q[1])) if ok else None) for k, p in pattern.items()}
    print(name, f"{len(ok)} of {(2*n+1)**2} points kept", pick, flush=True)
