"""Redraws Fig. 15 (growth rate against driver compliance) and Fig. 11 (3D growth of
the dominant wavelength) of Meehan, Daniel and Campey's case study with matplotlib.

    pip install ./crates/corrugation-py matplotlib
    python crates/corrugation-py/examples/redraw_figures.py [OUT_DIR]

Fig. 11 comes from a short 3D Monte Carlo (3 sets x 16 bogie passes) with the wear
calibration the case study derives (its row "3D wear calibration factor"); pass
--calibration to change it. The full configuration is `corrugation case-study`.
"""

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import corrugation as c  # noqa: E402


def fig15(site, out):
    pts = c.compliance(site, steps=21)
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.plot(100 * pts.compliance, 1e6 * pts.growth_rate, "o-", ms=3, label="Eq. (23), compliance mixture")
    ax.set_xlabel("driver compliance (%)")
    ax.set_ylabel("growth rate Gr (x 1e-6 per wheelset pass)")
    ax.set_title("Growth rate against driver compliance (Fig. 15)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "fig15_compliance.png", dpi=120)
    print(f"Fig. 15: Gr {pts.growth_rate[0]:.4e} at 0 %, {pts.growth_rate[len(pts.growth_rate) // 2]:.4e} at 50 %, "
          f"{pts.growth_rate[-1]:.4e} at 100 % compliance")


def fig11(site, out, calibration):
    r = c.simulate_3d(site, sets=3, passes=16, accel=1150, seed=1, wear_calibration=calibration,
                      estimator="smoothed")
    n = r.growth_curve_wheelset_passes
    gr = c.growth_rate(site).growth_rate
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.plot(n, r.growth_curve_mean, label=f"3D, mean of {r.sets} sets")
    ax.fill_between(n, r.growth_curve_mean - r.growth_curve_ci95, r.growth_curve_mean + r.growth_curve_ci95,
                    alpha=0.25, label="95 % CI")
    ax.plot(n, (1 + gr) ** n, "--", label=f"analytic (Eq. 23), Gr = {gr:.2e}")
    ax.set_xlabel("wheelset passes")
    ax.set_ylabel("dominant FFT peak / initial (-)")
    ax.set_title("Growth of the dominant wavelength, 3D model (Fig. 11)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "fig11_growth_3d.png", dpi=120)
    print(f"Fig. 11: 3D Gr {r.growth_rate:.3e} per wheelset pass at {1e3 * r.dominant_wavelength_m:.1f} mm")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("out", nargs="?", default="figures", help="output folder (created)")
    p.add_argument("--calibration", type=float, default=0.0388,
                   help="wear calibration factor of the 3D model (case study: about 0.039)")
    a = p.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    site = c.Site.case_study()
    fig15(site, out)
    fig11(site, out, a.calibration)
    print(f"written: {out / 'fig15_compliance.png'}, {out / 'fig11_growth_3d.png'}")


if __name__ == "__main__":
    main()
