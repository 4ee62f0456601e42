"""Python side of the overhead measurement: `growth_spectrum` of the case study on
the 10^4 log-spaced wavelengths (10-1000 mm) of the divan bench
`growth_spectrum_10k` (crates/corrugation/benches/spectrum.rs). Prints the median
and the minimum of 20 calls (ms).

    python crates/corrugation-py/benches/bench_spectrum.py
"""

import statistics
import time

import numpy as np

import corrugation as c

site = c.Site.case_study()
# The grid of WavelengthRange::default().log_grid(10_000).
grid = 0.01 * (1.0 / 0.01) ** (np.arange(10_000) / 9_999)
c.growth_spectrum(site, grid)  # warm-up
times = []
for _ in range(20):
    t = time.perf_counter()
    c.growth_spectrum(site, grid)
    times.append(time.perf_counter() - t)
print(f"growth_spectrum, 10^4 points: median {1e3 * statistics.median(times):.2f} ms, "
      f"fastest {1e3 * min(times):.2f} ms")
