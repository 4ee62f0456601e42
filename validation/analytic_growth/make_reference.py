"""Independent reference values of the expected growth spectrum G(lambda), Eq. (23)
in the corrected form of ERRATA.md, computed with scipy's adaptive QUADPACK (quad)
instead of the project's quadrature. Run: python3 make_reference.py > expected.csv

G(lambda) = exp(E_V[ln|H(2 pi V / lambda)|]) - 1,
H(W) = 1 + Kb - Kb * sum_i Kc_i w_i^2 / (w_i^2 - W^2 + 2j z_i w_i W),
V ~ Normal(mean, sd) truncated at V > 0.
"""
import math
import numpy as np
from scipy import integrate, special

CASES = [
    # name, kb, modes [(kc, omega_rad_s, zeta)], mean_kmh, sd_kmh
    ("table1_measured_sd", 2.4e-6, [(0.785, 850.0, 0.014)], 54.7, 4.6),
    ("table1_doubled_sd", 2.4e-6, [(0.785, 850.0, 0.014)], 54.7, 9.2),
    ("narrow_zeta_wide_spread", 2.4e-6, [(0.785, 850.0, 0.005)], 54.7, 10.94),
    ("two_modes", 3.0e-6, [(0.6, 850.0, 0.014), (0.4, 1400.0, 0.02)], 60.0, 5.0),
]
WAVELENGTHS_MM = [40.0, 80.0, 95.0, 100.0, 105.0, 110.0, 125.0, 150.0, 300.0]


def ln_abs_h(w, kb, modes):
    s = sum(kc * om**2 / (om**2 - w**2 + 2j * z * om * w) for kc, om, z in modes)
    dev = kb * (1.0 - s)
    return 0.5 * math.log1p(2.0 * dev.real + abs(dev) ** 2)


def expected_log_growth(lam, kb, modes, mean, sd):
    norm = 0.5 * special.erfc(-mean / sd / math.sqrt(2.0))
    pdf = lambda v: math.exp(-0.5 * ((v - mean) / sd) ** 2) / (sd * math.sqrt(2 * math.pi) * norm)
    k = 2 * math.pi / lam
    f = lambda v: ln_abs_h(k * v, kb, modes) * pdf(v)
    lo, hi = max(0.0, mean - 12 * sd), mean + 12 * sd
    res = [lam * om / (2 * math.pi) for _, om, _ in modes]
    pts = sorted(p for p in res if lo < p < hi)
    val, err = integrate.quad(f, lo, hi, points=pts or None, limit=2000, epsabs=1e-19, epsrel=1e-12)
    return val, err


print("# Reference G(lambda) by scipy.integrate.quad (QUADPACK QAGP), see make_reference.py")
print("case,wavelength_mm,growth_per_pass,quad_error_estimate")
for name, kb, modes, mean_kmh, sd_kmh in CASES:
    for lam_mm in WAVELENGTHS_MM:
        e, err = expected_log_growth(lam_mm / 1000.0, kb, modes, mean_kmh / 3.6, sd_kmh / 3.6)
        print(f"{name},{lam_mm},{math.expm1(e):.15e},{err:.2e}")
