#!/usr/bin/env python3
"""The large-depth law of the axisymmetric membrane shell (τ = ∞) past mirror buckling:
Δ = F/π + I √F + O(1), with I from the core problem solved here (scipy), independently of
the collocation codes (issue 11, item 5: the second check of the membrane at Δ = 10⁴).

Derivation (SI eqs. (6) [fvk1:mem], (7) [fvk2:mem]; first integral Z' = ρ + G/(2Ψ),
G = F/π − ρ², and (ρΨ')' − Ψ/ρ = ρ²/2 − G²/(8Ψ²)). Far from the indenter and from the ridge
the shell is the mirror-buckled cap, Ψ_m = F/(2πρ) − ρ/2 (Z' = 2ρ) for ρ² < F/π and the far
field Ψ₀ = ρ/2 − F/(2πρ) (Z = 0) beyond: both exact solutions. The ridge, where the two meet
at ρ² = F/π, has a width fixed in η = ρ² (Φ = ρΨ obeys Φ'' = (1/8)(1 − s²/(4Φ²)) there,
s = η − F/π, free of Δ) and changes Z by O(1). Near the indenter Ψ_m ≈ F/(2πρ) must turn
into Föppl's core Ψ ≈ aρ^{1/3}, a³ = 9F²/(64π²): they meet at ρ ~ F^{1/4}. With
x = ρ/F^{1/4}, Ψ = F^{3/4} ψ(x) and G = F/π (1 + O(F^{-1/2})), the core problem is

    (x ψ')' − ψ/x = x²/2 − 1/(8π² ψ²),   ψ ≈ a₁ x^{1/3} (a₁³ = 9/(64π²)) at 0,
    ψ → 1/(2πx) (the cap, exactly a solution) as x → ∞ (the departure decays like
    exp(−c x^{5/2})),

and Z' = F^{1/4}[x + 1/(2πψ)] against the cap's 2F^{1/4}x, so that the depth exceeds the
cap's F/π by √F ∫₀^∞ [1/(2πψ) − x] dx = I √F. Solved in s = x^{1/3} (unknowns ψ, xψ'),
cut at s₀ (ψ = a₁ s₀) and x = X (ψ = 1/(2πX)), I by quadrature. Output: I for X = 4, 6, 8
and s₀ = 1e-3, 1e-4, and √(2/π) (I agrees with it to 1e-12: Δ ≈ F/π + √(2F/π), i.e. the
ridge radius √(F/π) ≈ √Δ − 1/√2).

    python3 bench/ref_mirror_core.py
"""
import numpy as np
from scipy.integrate import quad, solve_bvp

PI = np.pi
A1 = (9 / (64 * PI ** 2)) ** (1 / 3)


def core_integral(X, s0=1e-4, tol=1e-10):
    def rhs(s, y):
        P, u = y
        x = s ** 3
        return np.vstack([3 * u / s, 3 * s ** 2 * (P / x + x ** 2 / 2 - 1 / (8 * PI ** 2 * P ** 2))])

    def bc(ya, yb):
        return np.array([ya[0] - A1 * s0, yb[0] - 1 / (2 * PI * X)])

    s = np.linspace(s0, X ** (1 / 3), 400)
    x = s ** 3
    P = np.where(x < 1, A1 * s / (1 + 2 * PI * A1 * s ** 4), 1 / (2 * PI * x))
    u = np.gradient(P, s) * s / 3
    r = solve_bvp(rhs, bc, s, np.vstack([P, u]), tol=tol, max_nodes=200000, bc_tol=tol)
    if r.status != 0:
        raise RuntimeError(r.message)

    def integrand(s):  # [1/(2πψ) − x] dx with dx = 3s² ds
        return (1 / (2 * PI * r.sol(s)[0]) - s ** 3) * 3 * s ** 2

    core = 3 / (4 * PI * A1) * s0 ** 2  # ∫₀^{s₀}: ψ = A1 s there
    return quad(integrand, s0, X ** (1 / 3), epsabs=1e-13, epsrel=1e-12, limit=500)[0] + core, r


if __name__ == "__main__":
    for X in [4.0, 6.0, 8.0]:
        for s0 in [1e-3, 1e-4]:
            i, r = core_integral(X, s0)
            print(f"X = {X}, s0 = {s0:g}: I = {i!r} ({r.x.size} nodes)")
    print(f"sqrt(2/pi) = {np.sqrt(2 / PI)!r}")
