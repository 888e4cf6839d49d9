#!/usr/bin/python3
"""Writes the meshes of scenes/meshes/: a car-like body (binary STL), a log (OBJ), and a bridge pier (binary STL).

Both are closed, outward-oriented surfaces in metres, at the scale of a laboratory flume (1:10):
  car.stl  0.40 m long (x), 0.18 m wide (y), 0.15 m high (z): a side profile with bonnet, cabin
           and boot, extruded across its width; the origin is on the ground under its middle.
  log.obj  a 12-sided prism, 0.08 m across and 0.40 m long along x, its origin at its centre.
  pier.stl a bridge pier for obstacles: a vertical prism of stadium section (round nose and tail),
           0.20 m long (x, along the flow), 0.08 m wide (y), 0.40 m high (z); origin under its middle.

  /usr/bin/python3 tools/make_meshes.py [--out scenes/meshes]
"""
import argparse
import math
import os
import struct


def signed_volume(vertices, triangles):
    v = 0.0
    for a, b, c in triangles:
        (ax, ay, az), (bx, by, bz), (cx, cy, cz) = vertices[a], vertices[b], vertices[c]
        v += (ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx)) / 6
    return v


def ear_clip(points):
    """Triangles (index triples) of a simple polygon given counter-clockwise in the plane."""
    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    def inside(p, a, b, c):
        return cross(a, b, p) >= 0 and cross(b, c, p) >= 0 and cross(c, a, p) >= 0

    left = list(range(len(points)))
    out = []
    while len(left) > 3:
        for k in range(len(left)):
            i, j, l = left[k - 1], left[k], left[(k + 1) % len(left)]
            a, b, c = points[i], points[j], points[l]
            if cross(a, b, c) <= 0:
                continue  # reflex corner
            if any(inside(points[m], a, b, c) for m in left if m not in (i, j, l)):
                continue
            out.append((i, j, l))
            left.pop(k)
            break
        else:
            raise ValueError("polygon is not simple or not counter-clockwise")
    out.append(tuple(left))
    return out


def extrude(profile, width):
    """Closed prism: the (x, z) profile swept over y in [-width/2, width/2]."""
    n = len(profile)
    vertices = [(x, -width / 2, z) for x, z in profile] + [(x, width / 2, z) for x, z in profile]
    triangles = []
    for a, b, c in ear_clip(profile):
        triangles.append((a, b, c))
        triangles.append((n + a, n + c, n + b))
    for k in range(n):
        a, b = k, (k + 1) % n
        triangles += [(a, n + a, n + b), (a, n + b, b)]
    if signed_volume(vertices, triangles) < 0:
        triangles = [(a, c, b) for a, b, c in triangles]
    return vertices, triangles


def write_binary_stl(path, vertices, triangles, header):
    with open(path, "wb") as f:
        f.write(("flotsam " + header + ", metres").encode().ljust(80, b" "))
        f.write(struct.pack("<I", len(triangles)))
        for t in triangles:
            p = [vertices[i] for i in t]
            u = [p[1][d] - p[0][d] for d in range(3)]
            w = [p[2][d] - p[0][d] for d in range(3)]
            nrm = (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0])
            length = math.sqrt(sum(c * c for c in nrm)) or 1.0
            f.write(struct.pack("<3f", *(c / length for c in nrm)))
            for q in p:
                f.write(struct.pack("<3f", *q))
            f.write(struct.pack("<H", 0))


def write_log_obj(path, radius=0.04, length=0.40, sides=12):
    with open(path, "w") as f:
        f.write("# flotsam log: a %d-sided prism along x, %.2f m across, %.2f m long\no log\n" % (sides, 2 * radius, length))
        for x in (-length / 2, length / 2):
            for k in range(sides):
                a = 2 * math.pi * k / sides
                f.write("v %.6f %.6f %.6f\n" % (x, radius * math.cos(a), radius * math.sin(a)))
        # caps as n-gons (convex: the reader fans them), sides as quads; counter-clockwise from outside
        f.write("f " + " ".join(str(k + 1) for k in reversed(range(sides))) + "\n")
        f.write("f " + " ".join(str(sides + k + 1) for k in range(sides)) + "\n")
        for k in range(sides):
            a, b = k + 1, (k + 1) % sides + 1
            f.write("f %d %d %d %d\n" % (a, b, sides + b, sides + a))


def pier(length=0.20, width=0.08, height=0.40, arc=8):
    """A stadium section in (x, y), swept up z from 0 to height."""
    r, half = width / 2, length / 2 - width / 2
    section = []
    for end, c in ((1, half), (-1, -half)):  # counter-clockwise: the nose at +x, then the tail
        for k in range(arc + 1):
            a = -math.pi / 2 + math.pi * k / arc + (0 if end > 0 else math.pi)
            section.append((c + r * math.cos(a), r * math.sin(a)))
    vertices, triangles = extrude(section, height)  # (x, sweep, y): sweep the section over its third axis
    vertices = [(x, y, s + height / 2) for x, s, y in vertices]  # the sweep becomes z, from 0 up
    if signed_volume(vertices, triangles) < 0:  # swapping two axes mirrors the surface
        triangles = [(a, c, b) for a, b, c in triangles]
    return vertices, triangles


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "scenes", "meshes"))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    # side profile, counter-clockwise in (x, z): underbody, boot, rear window, roof, windscreen, bonnet
    profile = [(-0.20, 0.02), (0.20, 0.02), (0.20, 0.07), (0.16, 0.09), (0.08, 0.09), (0.04, 0.15),
               (-0.10, 0.15), (-0.14, 0.09), (-0.20, 0.08)]
    vertices, triangles = extrude(profile, 0.18)
    write_binary_stl(os.path.join(args.out, "car.stl"), vertices, triangles, "car-like debris")
    write_log_obj(os.path.join(args.out, "log.obj"))
    print("car.stl: %d triangles, %.5f m^3; log.obj written to %s" % (len(triangles), signed_volume(vertices, triangles), args.out))
    vertices, triangles = pier()
    write_binary_stl(os.path.join(args.out, "pier.stl"), vertices, triangles, "bridge pier")
    print("pier.stl: %d triangles, %.5f m^3" % (len(triangles), signed_volume(vertices, triangles)))


if __name__ == "__main__":
    main()
