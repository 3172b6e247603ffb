"""The paper's loaded move operation through the Python API: peak cylinder forces.

Run: python examples/move_operation.py
"""

import argparse

import numpy as np

import excavator

argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args()

for payload in ("sae", "none"):
    model = excavator.load_model(payload=payload)
    op = excavator.move_operation(model, samples=301, duration=3.0)
    peaks = np.abs(op.force).max(axis=0) / 1e3
    print(
        f"payload {model.payload_mass:5.2f} kg, peak |F|: "
        + ", ".join(
            f"{name} {peak:.2f} kN"
            for name, peak in zip(excavator.hydraulics.CYLINDERS, peaks, strict=True)
        )
    )
