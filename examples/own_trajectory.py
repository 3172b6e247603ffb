"""Any joint trajectory, not only the paper's: raise the boom while curling the bucket.

The pieces are usable on their own: inverse dynamics (RNEA with payload), cylinder lengths
and their Jacobian (eqs. 20-29), extension rates and forces (eq. 19).
Run: python examples/own_trajectory.py
"""

import argparse

import numpy as np

import excavator

argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args()

model = excavator.load_model(payload="cece")
t = np.linspace(0.0, 2.0, 201)
w = np.pi / 2.0  # rad/s: a quarter period of the boom's swing up and down per second
q = np.column_stack([0 * t, 0.5 + 0.3 * np.sin(w * t), -1.8 + 0 * t, -2.0 - 0.4 * np.sin(w * t)])
qd = np.column_stack([0 * t, 0.3 * w * np.cos(w * t), 0 * t, -0.4 * w * np.cos(w * t)])
qdd = np.column_stack([0 * t, -0.3 * w**2 * np.sin(w * t), 0 * t, 0.4 * w**2 * np.sin(w * t)])

tau = excavator.dynamics.inverse_dynamics(model, q, qd, qdd)
length, dl_dq = excavator.hydraulics.cylinder_lengths(model.params, q)
force = excavator.hydraulics.cylinder_forces(tau, dl_dq)
rate = excavator.hydraulics.extension_rates(dl_dq, qd)
stroke, push = np.ptp(length[:, 1]), force[:, 1].max() / 1e3
power = (force[:, 1] * rate[:, 1]).max() / 1e3
print(
    f"boom cylinder: stroke used {stroke:.3f} m, peak push {push:.2f} kN, peak power {power:.2f} kW"
)
