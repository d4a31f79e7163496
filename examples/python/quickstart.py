#!/usr/bin/env python3
"""The README's Python example (ctest python_quickstart runs it): a case file, two keys set from
Python, a campaign in memory, and a flowfield sampled at a few points."""
import pathlib

import numpy as np

import icetraj

root = pathlib.Path(__file__).resolve().parents[2]
case = icetraj.load_case(root / "cases/uniform_2d_square_mc.yaml")
case["monte_carlo.samples"] = 2000          # the case file's key paths ...
case["fragment.thickness"] = "0.3 in"       # ... values and units
result = icetraj.run(case, threads=2)       # nothing written (out=None)
p, low, high = result.probability("engine_inlet")
print(f"P(inlet) = {p:.3f} [{low:.3f}, {high:.3f}]")
crossed = result.samples["status"] == "crossed"
print(f"mean crossing height {result.samples['y'][crossed].mean():.3f} m")

field = icetraj.Flowfield.read(root / "tests/data/meshes/mixed_ascii.vtu")
velocity, cell = field.sample(np.array([[0.3, 0.2, 0.7], [1.37, 0.41, 0.53]]))
print(velocity, cell)
