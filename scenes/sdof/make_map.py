#!/usr/bin/env python3
"""Writes scenes/sdof/map.geojson: a small procedural town for the SDOF "map" application
(reference/sdof/map_app.cpp; thesis §6.5.2, GIS layers). There is no internet access where
fcv is built, so instead of an OpenStreetMap extract this script draws a plausible town with a
fixed random seed: a street grid with jittered crossings and a curved avenue (roads), a
meandering river (rivers), a railway (rail), buildings in the blocks (buildings), two parks with
a pond cut out of one (parks, water) and points of interest (pois). Coordinates are metres on a
plane, x east, y north. Run: python3 scenes/sdof/make_map.py (writes the file beside itself)."""
import json
import math
import os
import random

WIDTH, HEIGHT = 2000.0, 1500.0   # the town's extent, metres
BLOCK = 200.0                    # street spacing
JITTER = 18.0                    # crossings move by up to this much
RIVER_Y, RIVER_AMPLITUDE, RIVER_WAVELENGTH = 430.0, 90.0, 900.0
RIVER_CLEARANCE = 45.0           # no building within this distance of the river's centre line
SEED = 16


def feature(layer, geometry, **props):
    return {"type": "Feature", "properties": {"layer": layer, **props}, "geometry": geometry}


def river_y(x):
    return RIVER_Y + RIVER_AMPLITUDE * math.sin(2 * math.pi * x / RIVER_WAVELENGTH)


def main():
    rnd = random.Random(SEED)
    nx, ny = int(WIDTH / BLOCK), int(HEIGHT / BLOCK)
    # jittered crossings; the border ones stay on the border
    grid = [[(i * BLOCK + (rnd.uniform(-JITTER, JITTER) if 0 < i < nx else 0),
              j * BLOCK + (rnd.uniform(-JITTER, JITTER) if 0 < j < ny else 0)) for j in range(ny + 1)] for i in range(nx + 1)]
    r2 = lambda p: [round(p[0], 2), round(p[1], 2)]
    features = []
    for i in range(nx + 1):
        features.append(feature("roads", {"type": "LineString", "coordinates": [r2(grid[i][j]) for j in range(ny + 1)]}, name=f"street {i}"))
    for j in range(ny + 1):
        features.append(feature("roads", {"type": "LineString", "coordinates": [r2(grid[i][j]) for i in range(nx + 1)]}, name=f"avenue {j}"))
    avenue = [r2((x, 1450 - 0.00032 * (x - 300) ** 2 - 0.2 * x)) for x in range(0, 2001, 50)]
    features.append(feature("roads", {"type": "LineString", "coordinates": [p for p in avenue if 0 <= p[1] <= HEIGHT]}, name="ring road"))

    river = [r2((x, river_y(x))) for x in range(0, 2001, 25)]
    features.append(feature("rivers", {"type": "LineString", "coordinates": river}, name="river"))
    features.append(feature("rail", {"type": "LineString", "coordinates": [[0, 1180], [700, 1230], [1400, 1150], [2000, 1290]]}, name="railway"))

    park_blocks = {(2, 5), (7, 3)}
    for i in range(nx):
        for j in range(ny):
            (x0, y0), (x1, y1) = grid[i][j], grid[i + 1][j + 1]
            inset = 14.0
            bx0, by0, bx1, by1 = x0 + inset, y0 + inset, x1 - inset, y1 - inset
            if (i, j) in park_blocks:
                ring = [[bx0, by0], [bx1, by0], [bx1, by1], [bx0, by1], [bx0, by0]]
                if (i, j) == (2, 5):  # a pond in the park: a hole in the park, a polygon of the water layer
                    cx, cy, r = 0.5 * (bx0 + bx1), 0.5 * (by0 + by1), 40.0
                    pond = [r2((cx + r * math.cos(a * math.pi / 12) * 1.3, cy + r * math.sin(a * math.pi / 12))) for a in range(24, -1, -1)]
                    features.append(feature("parks", {"type": "Polygon", "coordinates": [[r2(p) for p in ring], pond]}, name="town park"))
                    features.append(feature("water", {"type": "Polygon", "coordinates": [pond[::-1]]}, name="pond"))
                else:
                    features.append(feature("parks", {"type": "Polygon", "coordinates": [[r2(p) for p in ring]]}, name="garden"))
                continue
            # buildings: a row of lots along the block's two long sides
            lots = rnd.randint(3, 5)
            lot = (bx1 - bx0) / lots
            for side in (0, 1):
                for k in range(lots):
                    w = lot * rnd.uniform(0.55, 0.85)
                    d = (by1 - by0) * rnd.uniform(0.22, 0.38)
                    lx0 = bx0 + k * lot + 0.5 * (lot - w)
                    ly0 = by0 if side == 0 else by1 - d
                    box = [[lx0, ly0], [lx0 + w, ly0], [lx0 + w, ly0 + d], [lx0, ly0 + d]]
                    if any(abs(p[1] - river_y(p[0])) < RIVER_CLEARANCE for p in box) or \
                       abs(0.5 * (ly0 + ly0 + d) - river_y(lx0 + 0.5 * w)) < RIVER_CLEARANCE + d:
                        continue
                    features.append(feature("buildings", {"type": "Polygon", "coordinates": [[r2(p) for p in box + box[:1]]]}))
    for name, (x, y) in {"station": (705, 1205), "school": (1110, 905), "town hall": (1000, 700), "church": (520, 890),
                         "library": (1500, 300), "market": (300, 620)}.items():
        features.append(feature("pois", {"type": "Point", "coordinates": [x, y]}, name=name))
    doc = {"type": "FeatureCollection", "features": features}
    out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "map.geojson")
    with open(out, "w") as f:
        json.dump(doc, f, separators=(",", ":"))
        f.write("\n")
    print(out, len(features), "features")


if __name__ == "__main__":
    main()
