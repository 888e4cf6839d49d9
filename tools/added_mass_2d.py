#!/usr/bin/python3
"""Added-mass coefficient of a circle set moving from rest in a rectangular tank with a free surface,
ideal fluid, 2D: the potential problem of an impulsive start, solved by a boundary element method.

At the instant of a start from rest the water's acceleration potential phi obeys Laplace's equation, with
phi = 0 on the free surface (P = 0 there), d(phi)/dn = 0 on the walls and the floor, and d(phi)/dn = U.n on
the circle. The added mass along U is m_a = -rho * integral of phi (n.U) over the circle, and the coefficient
C_a = m_a / (rho pi R^2): 1 in an unbounded fluid, more near walls, less near a free surface. A circle of
density ratio s released from rest then starts at a = g (s - 1) / (s + C_a).

Constant straight panels, Gauss quadrature of the free-space Green's function -ln(r) / (2 pi), the panel's
own integral in closed form; direct dense solve (numpy). Written here because no Debian package solves
this mixed potential problem; the method is textbook (e.g. Katsikadelis, Boundary Elements, ch. 3).
--self-test checks it: a circle far from every boundary gives C_a = 1, and the release scene's tank
converges under panel refinement; it exits with 1 if either fails.

usage: added_mass_2d.py --tank W D --circle R --at X Y [--direction y] [--panels N]
       added_mass_2d.py --self-test
  W: the tank's width, D: the still water's depth (the free surface at y = D, the floor at y = 0), (m)
"""
import argparse
import sys

import numpy as np

GAUSS_X, GAUSS_W = np.polynomial.legendre.leggauss(8)


def boundary(width, depth, x, y, radius, panels):
    """Panels as (start, end, kind): the tank counter-clockwise (free surface 'D'), the circle clockwise
    ('C'), so that the normal to the right of travel points out of the water everywhere."""
    corners = np.array([(0, 0), (width, 0), (width, depth), (0, depth)], float)
    kinds = ["N", "N", "D", "N"]  # floor, right wall, free surface, left wall
    start, end, kind = [], [], []
    for k in range(4):
        a, b = corners[k], corners[(k + 1) % 4]
        n = max(8, int(round(panels * np.linalg.norm(b - a) / max(width, depth))))
        t = np.linspace(0, 1, n + 1)[:, None]
        pts = a + (b - a) * t
        start += list(pts[:-1])
        end += list(pts[1:])
        kind += [kinds[k]] * n
    th = np.linspace(0, -2 * np.pi, panels + 1)
    pts = np.stack([x + radius * np.cos(th), y + radius * np.sin(th)], 1)
    start += list(pts[:-1])
    end += list(pts[1:])
    kind += ["C"] * panels
    return np.array(start), np.array(end), np.array(kind)


def influence(p0, p1):
    """G[i, j] = integral over panel j of the Green's function at panel i's midpoint, H[i, j] of its normal
    derivative; the normals are to the right of travel."""
    mid, d = 0.5 * (p0 + p1), p1 - p0
    length = np.linalg.norm(d, axis=1)
    normal = np.stack([d[:, 1], -d[:, 0]], 1) / length[:, None]
    n = len(p0)
    G, H = np.zeros((n, n)), np.zeros((n, n))
    for j in range(n):
        q = mid[j] + 0.5 * GAUSS_X[:, None] * d[j]
        w = 0.5 * GAUSS_W * length[j]
        r = mid[:, None, :] - q[None, :, :]
        r2 = np.sum(r * r, 2)
        G[:, j] = -np.sum(np.log(r2) * w, 1) / (4 * np.pi)
        H[:, j] = np.sum((r @ normal[j]) / r2 * w, 1) / (2 * np.pi)
        G[j, j] = -length[j] * (np.log(length[j] / 2) - 1) / (2 * np.pi)  # closed form on its own panel
        H[j, j] = 0.0                                                    # straight panel
    return G, H, normal, length


def added_mass(width, depth, x, y, radius, direction=(0.0, 1.0), panels=400):
    """C_a of the circle at (x, y) moving along `direction` (a unit vector)."""
    p0, p1, kind = boundary(width, depth, x, y, radius, panels)
    G, H, normal, length = influence(p0, p1)
    circle, dirichlet = kind == "C", kind == "D"
    u = np.asarray(direction, float)
    flux = np.where(circle, normal @ u, 0.0)  # d(phi)/dn out of the water; 0 on walls, unknown on 'D'
    # phi/2 + H phi = G q at every midpoint; unknown phi where Neumann, unknown q where Dirichlet (phi = 0)
    A = 0.5 * np.eye(len(kind)) + H
    M = np.where(dirichlet[None, :], -G, A)
    rhs = G[:, ~dirichlet] @ flux[~dirichlet]
    phi = np.where(dirichlet, 0.0, np.linalg.solve(M, rhs))
    body_normal = -normal[circle]  # out of the body, into the water
    return -np.sum(phi[circle] * (body_normal @ u) * length[circle]) / (np.pi * radius ** 2)


def self_test():
    """The unbounded limit and the convergence under refinement; exits with 1 if either fails."""
    free = added_mass(2.4, 2.4, 1.2, 1.2, 0.02, panels=200)  # 120 R: the tank's own share is about 5e-4
    coarse, fine = (added_mass(0.6, 0.6, 0.3, 0.35, 0.05, panels=n) for n in (100, 200))
    ok = abs(free - 1) < 2e-3 and abs(fine - coarse) < 1e-3
    print(f"self-test: far from every boundary C_a = {free:.5f} (1 expected); scenes/release_2d.yaml's tank "
          f"{coarse:.5f} with 100 panels, {fine:.5f} with 200: {'passed' if ok else 'FAILED'}")
    sys.exit(0 if ok else 1)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--self-test", action="store_true")
    ap.add_argument("--tank", type=float, nargs=2, metavar=("W", "D"))
    ap.add_argument("--circle", type=float, metavar="R")
    ap.add_argument("--at", type=float, nargs=2, metavar=("X", "Y"))
    ap.add_argument("--direction", choices=["x", "y"], default="y")
    ap.add_argument("--panels", type=int, default=400, help="panels on the circle (the tank's longer side alike)")
    a = ap.parse_args()
    if a.self_test:
        self_test()
    if a.tank is None or a.circle is None or a.at is None:
        ap.error("--tank, --circle and --at are required (or --self-test)")
    (w, d), r, (x, y) = a.tank, a.circle, a.at
    if min(w, d, r, a.panels) <= 0 or not (r < x < w - r and r < y < d - r):
        sys.exit("added_mass_2d.py: the circle must lie inside the water, clear of every boundary")
    u = (1.0, 0.0) if a.direction == "x" else (0.0, 1.0)
    c = added_mass(w, d, x, y, r, u, a.panels)
    print(f"C_a = {c:.5f}  (circle R = {r} m at ({x}, {y}) m, moving along {a.direction}, in a {w} m wide tank, "
          f"water {d} m deep, {a.panels} panels on the circle)")


if __name__ == "__main__":
    main()
