"""Fig. 3 of Vella et al. (EPL 2015): the force F = f/(pℓ_p²) against the depth Δ = δR/ℓ_p².
Run: python fig3.py [out.png]  (needs matplotlib)."""
import sys
import matplotlib.pyplot as plt
import numpy as np
import shellindent as si

c, on = si.constants(), si.onset()
axi = si.axisym(np.geomspace(0.1, 50, 40))  # the perfectly axisymmetric (membrane) shell
ft = si.tension_field(on.delta_c + np.geomspace(2e-3, 1000, 60))  # wrinkled: tension field
d = np.array([1.0, 1000.0])
plt.loglog(ft.delta, ft.force, "k-", label="tension field")
plt.loglog(d, c.stiffness * d, "k--", label=f"F = {c.stiffness:.3f} Δ")
plt.loglog(axi.delta, axi.force, "k-.", label="axisymmetric")
plt.loglog(d, np.pi * d, "k:", label="mirror buckling F = πΔ")
plt.loglog(on.delta_c, on.force_c, "ks", label=f"onset of wrinkling, Δ_c = {on.delta_c:.2f}")
plt.xlabel("Δ = δR/ℓ_p²"), plt.ylabel("F = f/(pℓ_p²)"), plt.legend()
plt.savefig(sys.argv[1] if len(sys.argv) > 1 else "fig3.png", dpi=150)
