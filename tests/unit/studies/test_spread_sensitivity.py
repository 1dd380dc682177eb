#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""studies/calibrate/spread_sensitivity.py: its chi-square p-value has the stated size on
synthetic residuals (Gaussian, known spread), and an inflated spread is detected as such."""
import os
import random
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "..", "studies", "calibrate"))
import spread_sensitivity as s  # noqa: E402


def rejection_rate(n, true_sd, assumed_sd, trials=4000, seed=1):
    rng = random.Random(seed)
    bad = 0
    for _ in range(trials):
        c = sum((rng.gauss(0, true_sd) / assumed_sd) ** 2 for _ in range(n))
        bad += s.chi2_sf(c, n) < 0.05
    return bad / trials


ok = True
for n in (1, 3, 8):
    r = rejection_rate(n, 2.0, 2.0, seed=n)
    print("[coverage] chi2 p-value, n = %d residuals at their stated spread: P(p < 0.05) = %.3f" % (n, r))
    ok &= 0.04 < r < 0.06
r = rejection_rate(3, 4.0, 2.0, seed=9)
print("[power] residuals twice the assumed spread, n = 3: P(p < 0.05) = %.3f" % r)
ok &= r > 0.5
for x, k, want in ((3.841458820694124, 1, 0.05), (11.070497693516351, 5, 0.05), (2.0, 2, 0.36787944117144233)):
    ok &= abs(s.chi2_sf(x, k) - want) < 1e-9
sys.exit(0 if ok else 1)
