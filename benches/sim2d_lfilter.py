#!/usr/bin/env python3
"""The 2D model's pass loop written with scipy.signal.lfilter, for comparison with
the Rust benchmark `cargo bench -p corrugation --bench sim2d` (nine_months_time_domain).

Same model and discretisation as crates/corrugation/src/sim2d/kernel.rs: per pass at
speed V ~ N(54.7, 4.6) km/h, the case-study mode (Kc 0.785, omega 850 rad/s,
zeta 0.014) is driven from rest by the profile (first-order hold, exact), and
z <- z + Kb (z + u). Profile: 24 m at 1 mm. Not part of the test suite.

    pip install numpy scipy
    python3 benches/sim2d_lfilter.py [passes]      # default 20000, extrapolated to 265000
"""
import sys
import time

import numpy as np
from scipy.signal import lfilter

# The same FOH step of one mode as the replay script (both mirror kernel.rs).
from sim2d_replay_lfilter import coefficients as mode_coefficients

KB, KC, OMEGA, ZETA = 2.4e-6, 0.785, 850.0, 0.014
DX, N = 0.001, 24_000
NINE_MONTHS = 265_000


def coefficients(h):
    """Direct-form b, a and the first-step gain of the FOH step (as kernel.rs)."""
    return mode_coefficients(KC, OMEGA, ZETA, h)


def main():
    passes = int(sys.argv[1]) if len(sys.argv) > 1 else 20_000
    rng = np.random.default_rng(1)
    x = np.arange(N) * DX
    z = 1e-6 * np.sin(2 * np.pi * x / 0.1) + 1e-7 * rng.standard_normal(N)
    speeds = rng.normal(54.7 / 3.6, 4.6 / 3.6, passes)
    t0 = time.perf_counter()
    for v in speeds:
        b, a, ga = coefficients(DX / v)
        # Initial conditions of the transposed direct form that make u0 = 0 and
        # u1 = ga z0 + gb z1, i.e. the state-space response from rest.
        zi = np.array([-b[0] * z[0], (ga - b[1]) * z[0]])
        u, _ = lfilter(b, a, z, zi=zi)
        z = z + KB * (z + u)
    dt = time.perf_counter() - t0
    rate = passes * N / dt
    print(f"passes {passes}, {dt:.2f} s, {dt / passes * 1e6:.1f} us/pass, "
          f"{rate:.3e} sample-mode updates/s; 9 months ({NINE_MONTHS} passes) "
          f"extrapolated: {dt / passes * NINE_MONTHS:.1f} s")


if __name__ == "__main__":
    main()
