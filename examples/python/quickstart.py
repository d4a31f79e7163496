#!/usr/bin/env python3
"""The README's Python example, run from the source tree (ctest python_quickstart): a case file, two
keys set from Python, a campaign in memory, and a flowfield sampled at two points."""
import numpy as np

import icetraj

case = icetraj.load_case("cases/uniform_2d_square_mc.yaml")
case["monte_carlo.samples"] = 2000          # the case file's key paths ...
case["fragment.thickness"] = "0.3 in"       # ... values and units, checked at once
result = icetraj.run(case, threads=2)       # nothing written (out=None); the GIL is released
p, low, high = result.probability("engine_inlet")
crossed = result.samples["status"] == "crossed"   # samples.csv's columns as numpy arrays
print(p, result.samples["y"][crossed].mean())

field = icetraj.Flowfield.read("tests/data/meshes/mixed_ascii.vtu")
velocity, cell = field.sample(np.array([[0.3, 0.2, 0.7], [1.37, 0.41, 0.53]]))
print(velocity, cell)
