#!/usr/bin/env python3
"""The Python boundary's cost on a whole campaign (issue 17's bar: icetraj.run within 5% of
icetraj-batch on the same case).

Runs, alternating, each --repeat times, every one in a fresh process (a second campaign in one
process finds the heap already grown, which would flatter it):
  batch     icetraj-batch CASE --samples N --no-plots --quiet --out TMP
  run       /usr/bin/python3: import icetraj, load_case(CASE), run(case), nothing written
  run+out   the same with out=TMP (the files icetraj-batch writes, no plots)
and prints, for each, the process's wall time (start, case, flowfield load, campaign, outputs), its
CPU time (user + system, all threads: less disturbed than wall time by other programs on a busy
machine) and the campaign's own wall_time_s (summary.json's), their medians, and the medians' ratios
to batch's.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_run_bench.py --batch build/tools/icetraj-batch \\
        --case cases/wing_iced.yaml --samples 60000 --repeat 3
"""
import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

RUN = """
import json, sys, icetraj
case = icetraj.load_case(sys.argv[1])
case["monte_carlo.samples"] = int(sys.argv[2])
r = icetraj.run(case, threads=None if sys.argv[3] == "-" else int(sys.argv[3]), out=None if sys.argv[4] == "-" else sys.argv[4])
print(json.dumps(r.summary["wall_time_s"]))
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--batch", required=True, help="the icetraj-batch program")
    ap.add_argument("--case", default="cases/wing_iced.yaml")
    ap.add_argument("--samples", type=int, default=60000)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--threads", type=int, default=None)
    args = ap.parse_args()

    def batch(out):
        threads = [] if args.threads is None else ["--threads", str(args.threads)]
        subprocess.run([args.batch, args.case, "--samples", str(args.samples), "--no-plots", "--quiet", "--out", out,
                        *threads], check=True, stdout=subprocess.DEVNULL)
        with open(os.path.join(out, "summary.json")) as f:
            return json.load(f)["wall_time_s"]

    def run(out, write):
        threads = "-" if args.threads is None else str(args.threads)
        p = subprocess.run([sys.executable, "-c", RUN, args.case, str(args.samples), threads,
                            os.path.join(out, "o") if write else "-"], check=True, capture_output=True, text=True)
        return json.loads(p.stdout)

    ways = {"batch": batch, "run": lambda out: run(out, False), "run+out": lambda out: run(out, True)}
    wall, cpu, campaign = ({k: [] for k in ways} for _ in range(3))
    for _ in range(args.repeat):
        for name, f in ways.items():
            with tempfile.TemporaryDirectory() as out:
                r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
                t0 = time.perf_counter()
                campaign[name].append(f(out))
                wall[name].append(time.perf_counter() - t0)
                r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
                cpu[name].append(r1.ru_utime + r1.ru_stime - r0.ru_utime - r0.ru_stime)
    for what, times in (("process wall", wall), ("process CPU", cpu), ("campaign wall", campaign)):
        base = statistics.median(times["batch"])
        for name in ways:
            m = statistics.median(times[name])
            print(f"{what:13s} {name:8s} median {m:7.3f} s  ratio {m / base:.3f}  ({', '.join(f'{t:.3f}' for t in times[name])})")


if __name__ == "__main__":
    main()
