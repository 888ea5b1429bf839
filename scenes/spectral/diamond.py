#!/usr/bin/env python3
"""Writes diamond.obj: a round brilliant cut (57 facets) as the intersection of its facets'
half-spaces, each facet a flat polygon with its own normal (so that caustic shades it flat).

Proportions after Tolkowsky's ideal brilliant: girdle diameter 2, crown angle 34.5 degrees,
pavilion angle 40.75 degrees (so the pavilion is 0.86 deep), a table of about 53 % of the
diameter, a thin girdle. Each facet is a plane given by its azimuth, its angle to the girdle
plane and a point it passes through; clipping a large square in each plane by every other
plane's half-space leaves the facet. Run: python3 scenes/spectral/diamond.py
"""
import math
import os

GIRDLE = 0.012  # half the girdle's thickness
CROWN, PAVILION = math.radians(34.5), math.radians(40.75)
TABLE_VERTEX = 0.565  # the table octagon's corner radius (53 % of the diameter edge to edge)


def plane(azimuth, angle, through, up):
    """The facet at `azimuth` tilted `angle` from the girdle plane, through point `through`,
    facing up (crown) or down (pavilion): (normal, offset) with normal . x <= offset inside."""
    a = math.radians(azimuth)
    s, c = math.sin(angle), math.cos(angle)
    n = (s * math.cos(a), c if up else -c, s * math.sin(a))
    return n, sum(ni * pi for ni, pi in zip(n, through))


def on_girdle(azimuth, y):
    a = math.radians(azimuth)
    return (math.cos(a), y, math.sin(a))


planes = []
crown_height = GIRDLE + (1 - TABLE_VERTEX) * math.tan(CROWN)
planes.append(((0.0, 1.0, 0.0), crown_height))  # the table
for j in range(8):
    main = 45.0 * j
    between = main + 22.5
    # Bezels (kites) reach from the girdle to the table's corners.
    planes.append(plane(main, CROWN, on_girdle(main, GIRDLE), True))
    # Stars: from the table's edges, shallower.
    edge = TABLE_VERTEX * math.cos(math.radians(22.5))
    a = math.radians(between)
    planes.append(plane(between, math.radians(21.5),
                        (edge * math.cos(a), crown_height, edge * math.sin(a)), True))
    # Upper and lower girdle facets, in pairs either side of `between`.
    for side in (-1, 1):
        az = between + side * 11.0
        planes.append(plane(az, math.radians(41.5), on_girdle(between, GIRDLE), True))
        planes.append(plane(az, math.radians(42.5), on_girdle(between, -GIRDLE), False))
    # Pavilion mains meet at the culet.
    planes.append(plane(main, PAVILION, on_girdle(main, -GIRDLE), False))
for k in range(16):  # the girdle's sixteen sides
    a = math.radians(22.5 * k + 11.25)
    planes.append(((math.cos(a), 0.0, math.sin(a)), math.cos(math.radians(11.25))))


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def normalize(a):
    length = math.sqrt(dot(a, a))
    return tuple(x / length for x in a)


def clip(poly, n, d):
    """The part of convex polygon `poly` with n . x <= d."""
    out = []
    for i, p in enumerate(poly):
        q = poly[(i + 1) % len(poly)]
        dp, dq = dot(n, p) - d, dot(n, q) - d
        if dp <= 0:
            out.append(p)
        if (dp < 0) != (dq < 0) and dp != dq:
            t = dp / (dp - dq)
            out.append(tuple(pi + t * (qi - pi) for pi, qi in zip(p, q)))
    return out


def area(poly):
    total = (0.0, 0.0, 0.0)
    for i in range(1, len(poly) - 1):
        c = cross(sub(poly[i], poly[0]), sub(poly[i + 1], poly[0]))
        total = tuple(x + y for x, y in zip(total, c))
    return 0.5 * math.sqrt(dot(total, total))


facets = []
for i, (n, d) in enumerate(planes):
    # A large square in the plane, then every other half-space.
    helper = (1.0, 0.0, 0.0) if abs(n[0]) < 0.9 else (0.0, 0.0, 1.0)
    u = normalize(cross(n, helper))
    v = cross(n, u)
    centre = tuple(ni * d for ni in n)
    poly = [tuple(c + 10 * (su * ui + sv * vi) for c, ui, vi in zip(centre, u, v))
            for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
    # Counter-clockwise seen from outside: (u, v, n) is right-handed.
    for j, (m, e) in enumerate(planes):
        if j != i and poly:
            poly = clip(poly, m, e)
    if len(poly) >= 3 and area(poly) > 1e-6:
        facets.append((n, poly))

here = os.path.dirname(os.path.abspath(__file__))
with open(os.path.join(here, "diamond.obj"), "w") as f:
    f.write("# A round brilliant cut, %d facets: written by diamond.py (run it to remake)\n"
            % len(facets))
    v_index = 1
    for k, (n, poly) in enumerate(facets):
        for p in poly:
            f.write("v %.6f %.6f %.6f\n" % p)
        f.write("vn %.6f %.6f %.6f\n" % n)
        for t in range(1, len(poly) - 1):
            a, b, c = v_index, v_index + t, v_index + t + 1
            f.write("f %d//%d %d//%d %d//%d\n" % (a, k + 1, b, k + 1, c, k + 1))
        v_index += len(poly)
print("%d facets" % len(facets))
