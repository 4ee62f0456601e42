# Independent second method for the Hertz m, n coefficients: SciPy's complete elliptic
# integrals (Cephes) and Brent's root finder, Johnson (1985) Eq. 4.39-4.41.
# Run: python3 exact_scipy.py > exact_scipy.csv
import math
import scipy.special as sp
from scipy.optimize import brentq

print("# m, n from exact elliptic integrals (scipy.special.ellipk/ellipe, parameter e^2)")
print("beta_deg,m,n")
for beta in [10, 20, 30, 40, 50, 60, 70, 80]:
    cb = math.cos(math.radians(beta))
    A, B = (1 - cb) / 2, (1 + cb) / 2
    def f(r):
        e2 = 1 - r * r
        K, E = sp.ellipk(e2), sp.ellipe(e2)
        return (E / (r * r) - K) / (K - E) - B / A
    r = brentq(f, 1e-6, 1 - 1e-9, xtol=1e-15, rtol=1e-15)
    e2 = 1 - r * r
    K, E = sp.ellipk(e2), sp.ellipe(e2)
    m = (2 * (K - E) * (A + B) / (math.pi * A * e2)) ** (1 / 3)
    print(f"{beta},{m:.12f},{m * r:.12f}")
