#!/usr/bin/python3
"""The structure of seed 001's tuned sloshing absorber (Marsh et al. 2010) as flotsam scene keys.

usage: tld_structure.py [--spacing DX] [--cycles N] [--container-mass KG]

The paper gives the whole structure: 16.6 kg, 3.2 kg m^2 about the pivot, a damping ratio of 0.015, the
container (340 x 142 mm section, 230 mm wide) 670 mm above the pivot, and the uncontrolled structure's
"just over seven cycles in the first 22 s" from a release at 16 degrees. It does not give the springs'
stiffness, how the mass is split, or where its centre is. This tool chooses them, and says so:
- the container's own mass (default 1.5 kg), uniform over walls 3 spacings thick; its underside 0.67 m
  above the pivot;
- the rest (the arm) with its centre of mass half-way up to the container (a uniform arm), and its own
  inertia whatever makes the total 3.2 kg m^2 about the pivot;
- the stiffness k of the hinge's spring such that the structure, an inverted pendulum
  I theta'' + c theta' + k theta - M g l sin(theta) = 0, makes --cycles cycles (default 7.1) in the first
  22 s after a release from 16 degrees (the nonlinear equation, integrated by RK4: at 16 degrees the
  gravity term's sin makes the swing 1-2 % faster than the linear one);
- the damper c = 2 zeta sqrt((k - M g l) I), the linear damping ratio 0.015.
It prints the keys of scenes/tld_*.yaml and the linear constants the tests compare with.
"""
import argparse
import math

G = 9.81
MASS, INERTIA, ZETA, THETA0 = 16.6, 3.2, 0.015, math.radians(16.0)
INNER_LENGTH, INNER_HEIGHT, DEPTH, BASE = 0.340, 0.142, 0.23, 0.67


def container(dx, mass):
    """Inner length on the spacing, wall thickness, and the container's centre of mass above the inner
    floor and inertia about that centre (2D section of DEPTH; uniform walls)."""
    L = math.floor(INNER_LENGTH / dx + 1e-9) * dx
    t = 3 * dx
    boxes = [((0.0, -t / 2), (L + 2 * t, t)), ((-(L + t) / 2, INNER_HEIGHT / 2), (t, INNER_HEIGHT)),
             (((L + t) / 2, INNER_HEIGHT / 2), (t, INNER_HEIGHT))]
    area = sum(w * h for _, (w, h) in boxes)
    parts = [(mass * w * h / area, cx, cy, w, h) for (cx, cy), (w, h) in boxes]
    yc = sum(m * cy for m, _, cy, _, _ in parts) / mass
    Ic = sum(m * (w * w + h * h) / 12 + m * (cx * cx + (cy - yc) ** 2) for m, cx, cy, w, h in parts)
    return L, t, yc, Ic


def swing(k, c, M, l, I, theta0=THETA0, t_end=22.0, dt=1e-3):
    """Zero-crossing times of the nonlinear inverted pendulum released from rest at theta0."""
    f = lambda th, w: (-c * w - k * th + M * G * l * math.sin(th)) / I
    th, w, t, crossings = theta0, 0.0, 0.0, []
    while t < t_end:
        k1 = (w, f(th, w))
        k2 = (w + dt / 2 * k1[1], f(th + dt / 2 * k1[0], w + dt / 2 * k1[1]))
        k3 = (w + dt / 2 * k2[1], f(th + dt / 2 * k2[0], w + dt / 2 * k2[1]))
        k4 = (w + dt * k3[1], f(th + dt * k3[0], w + dt * k3[1]))
        th_new = th + dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        w += dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        if th_new * th < 0:
            crossings.append(t + dt * th / (th - th_new))
        th, t = th_new, t + dt
    return crossings


def cycles_in(crossings, t_end=22.0):
    period = 2 * (crossings[-1] - crossings[0]) / (len(crossings) - 1)
    return t_end / period


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--spacing", type=float, default=0.0011)
    ap.add_argument("--cycles", type=float, default=7.1)
    ap.add_argument("--container-mass", type=float, default=1.5)
    a = ap.parse_args()
    L, t, yc, Ic = container(a.spacing, a.container_mass)
    floor = BASE + t  # the inner floor above the pivot
    arm_mass, arm_height = MASS - a.container_mass, BASE / 2
    container_pivot = Ic + a.container_mass * (floor + yc) ** 2
    arm_inertia = INERTIA - container_pivot - arm_mass * arm_height ** 2
    l = (arm_mass * arm_height + a.container_mass * (floor + yc)) / MASS
    # k: bisection on the cycles the nonlinear swing makes in 22 s (more stiffness, more cycles)
    damper = lambda k: 2 * ZETA * math.sqrt((k - MASS * G * l) * INERTIA)
    lo, hi = MASS * G * l + 1.0, MASS * G * l + 200.0
    for _ in range(60):
        k = 0.5 * (lo + hi)
        if cycles_in(swing(k, damper(k), MASS, l, INERTIA)) < a.cycles:
            lo = k
        else:
            hi = k
    k = 0.5 * (lo + hi)
    c = damper(k)
    wn = math.sqrt((k - MASS * G * l) / INERTIA)
    print(f"# container: inner {L:.6g} x {INNER_HEIGHT} m, walls {t:.6g} m, {a.container_mass} kg, its centre "
          f"{floor + yc:.4f} m above the pivot")
    print(f"# arm: {arm_mass:.4g} kg, centre {arm_height} m above the pivot, own inertia {arm_inertia:.5f} kg m^2")
    print(f"# whole structure: {MASS} kg, centre {l:.4f} m above the pivot, {INERTIA} kg m^2 about it")
    print(f"# linear: w_n = sqrt((k - M g l) / I) = {wn:.4f} rad/s, zeta = {ZETA}; "
          f"gravity's negative stiffness M g l = {MASS * G * l:.3f} N m/rad")
    print(f"# nonlinear swing from 16 deg: {cycles_in(swing(k, c, MASS, l, INERTIA)):.3f} cycles in 22 s")
    print(f"    shape: {{ container: {{ inner: [{L:.6g}, {INNER_HEIGHT}], wall: {t:.6g} }} }}")
    print(f"    mass: {a.container_mass}")
    print(f"    structure: {{ mass: {arm_mass:.6g}, center_of_mass: [0, {arm_height - floor:.6g}], inertia: {arm_inertia:.6g} }}")
    print(f"    position: [{floor * math.sin(THETA0):.6f}, {floor * math.cos(THETA0):.6f}]   # 16 degrees about the pivot")
    print(f"    orientation: {-THETA0:.8f}")
    print(f"    joint: {{ kind: hinge, pivot: [0, 0], stiffness: {k:.5g}, damping: {c:.5g} }}")


if __name__ == "__main__":
    main()
