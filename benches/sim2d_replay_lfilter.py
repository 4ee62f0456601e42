#!/usr/bin/env python3
"""The 2D replay of issue 13 written with scipy.signal.lfilter, for comparison with
`corrugation simulate-2d --speed-log` (same model, same discretisation as
crates/corrugation/src/sim2d/kernel.rs): every pass at the next logged speed (file
order, cycling) drives each mode from rest over the profile (first-order hold,
exact), and z <- z + Kb (z + sum of the modes' u). Not part of the test suite.

    python3 benches/sim2d_replay_lfilter.py SITE.toml PROFILE.csv SPEEDS.csv PASSES [RUST_OUT_DIR]

With RUST_OUT_DIR (the --out of the same simulate-2d run) the final profile is
compared with the tool's profile_final.csv (an independent check of the kernel).
Prints the loop time, the sample-mode update rate and, with the check, the largest
difference in um.
"""
import sys
import time
import tomllib

import numpy as np
from scipy.linalg import expm
from scipy.signal import lfilter


def read_csv(path, column):
    rows = [l for l in open(path) if l.strip() and not l.startswith("#")]
    head = rows[0].strip().split(",")
    i = head.index(column)
    return np.array([float(r.split(",")[i]) for r in rows[1:]])


def coefficients(kc, omega, zeta, h):
    """Direct-form b, a and the first-step gain of the FOH step (as kernel.rs)."""
    th = omega * h
    m = np.zeros((4, 4))
    m[0, 1] = th
    m[1, 0] = -th
    m[1, 1] = -2 * zeta * th
    m[1, 2] = -kc * th
    m[2, 3] = 1.0
    e = expm(m)
    phi = e[:2, :2]
    ga = e[:2, 2] - e[:2, 3]
    gb = e[:2, 3]
    n0 = gb[0]
    n1 = ga[0] - phi[1, 1] * gb[0] + phi[0, 1] * gb[1]
    n2 = phi[0, 1] * ga[1] - phi[1, 1] * ga[0]
    a1 = phi[0, 0] + phi[1, 1]
    a2 = phi[0, 0] * phi[1, 1] - phi[0, 1] * phi[1, 0]
    return np.array([n0, n1, n2]), np.array([1.0, -a1, a2]), ga[0]


def main():
    site_path, profile_path, speeds_path, passes = sys.argv[1:5]
    passes = int(passes)
    site = tomllib.load(open(site_path, "rb"))
    kb = site["model"]["kb"]
    modes = [(m["kc"], m["natural_frequency_rad_s"], m["damping_ratio"])
             for m in site["model"]["modes"]]
    x = read_csv(profile_path, "distance_m")
    z = read_csv(profile_path, "height_um") * 1e-6
    dx = (x[-1] - x[0]) / (len(x) - 1)
    log = read_csv(speeds_path, "speed_kmh") / 3.6
    t0 = time.perf_counter()
    for k in range(passes):
        h = dx / log[k % len(log)]
        total = np.zeros_like(z)
        for kc, omega, zeta in modes:
            b, a, ga = coefficients(kc, omega, zeta, h)
            # Initial conditions of the transposed direct form that make u0 = 0 and
            # u1 = ga z0 + gb z1, i.e. the state-space response from rest.
            zi = np.array([-b[0] * z[0], (ga - b[1]) * z[0]])
            u, _ = lfilter(b, a, z, zi=zi)
            total += u
        z = z + kb * (z + total)
    dt = time.perf_counter() - t0
    print(f"passes {passes}, modes {len(modes)}, samples {len(z)}: loop {dt:.2f} s, "
          f"{passes * len(z) * len(modes) / dt:.3e} sample-mode updates/s")
    if len(sys.argv) > 5:
        rust = read_csv(f"{sys.argv[5]}/profile_final.csv", "height_um")
        print(f"largest difference to the tool's profile_final.csv: "
              f"{np.max(np.abs(rust - z * 1e6)):.2e} um (of {np.max(np.abs(z)) * 1e6:.1f} um)")


if __name__ == "__main__":
    main()
