#!/usr/bin/env python3
"""A study in a few lines: how the chance that a shed ice plate reaches the engine inlet depends on
how high above the leading edge it leaves the wing.

The case is cases/uniform_2d_square_mc.yaml (square plates shed in 2D uniform 220 kt flow, thesis
section 6.1.3.1); its release height, release.position[1], is swept over a range, a Monte Carlo
campaign is run at each height, and P(inlet) with its 95% interval is plotted against it.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/inlet_study.py --png inlet_study.png
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")  # files only: no display needed
import matplotlib.pyplot as plt
import numpy as np

import icetraj

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default=ROOT / "cases/uniform_2d_square_mc.yaml")
    ap.add_argument("--samples", type=int, default=5000, help="samples per height")
    ap.add_argument("--points", type=int, default=9, help="release heights between 0 and 1.2 ft")
    ap.add_argument("--png", default="inlet_study.png")
    args = ap.parse_args()

    case = icetraj.load_case(args.case)
    case["monte_carlo.samples"] = args.samples
    heights_ft = np.linspace(0.0, 1.2, args.points)
    p, low, high = [], [], []
    for h in heights_ft:
        case["release.position[1]"] = f"{h} ft"
        result = icetraj.run(case)  # in memory: nothing is written
        pi, lo, hi = result.probability("engine_inlet")
        p.append(pi), low.append(lo), high.append(hi)
        print(f"release height {h:5.2f} ft: P(inlet) = {pi:.4f}  [{lo:.4f}, {hi:.4f}]")

    p, low, high = map(np.array, (p, low, high))
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.fill_between(heights_ft, low, high, alpha=0.3, label="95% interval")
    ax.plot(heights_ft, p, "o-", label="P(inlet)")
    ax.set_xlabel("release height above the leading edge (ft)")
    ax.set_ylabel("probability of reaching the inlet")
    ax.set_title(f"{args.samples} samples per height")
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.png, dpi=100)
    print(f"wrote {args.png}")


if __name__ == "__main__":
    main()
