"""A small push-recovery study: the proposed controller against CI-MPC alone over seeds.

Each seed draws the push time of the 'push' scenario; both controllers meet the same draws
(paired), walks run two at a time in threads (the module releases the GIL).

    PYTHONPATH=build/python python3 examples/python/push_study.py --seeds 10 --out push_study
"""
import argparse
import math
import os
from concurrent.futures import ThreadPoolExecutor

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import cimpc  # noqa: E402


def wilson(successes, n, z=1.959964):
    """Wilson 95 % interval of a success rate."""
    if n == 0:
        return 0.0, 1.0
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return centre - half, centre + half


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10, help="seeds 0..N-1")
    parser.add_argument("--duration", type=float, default=None, help="[s] (default: the scenario's)")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--quick", action="store_true", help="2 seeds, 8.5 s each: 1 s past the push (CI)")
    parser.add_argument("--out", default="push_study", help="output folder")
    args = parser.parse_args()
    seeds = range(2 if args.quick else args.seeds)
    duration = 8.5 if args.quick else args.duration
    controllers = ["proposed", "mpc"]

    def run(job):
        controller, seed = job
        return job, cimpc.walk("push", controller, seed=seed, duration=duration).summary

    jobs = [(c, s) for s in seeds for c in controllers]
    with ThreadPoolExecutor(args.jobs) as pool:
        summaries = dict(pool.map(run, jobs))
    rates = {}
    for c in controllers:
        ok = sum(not summaries[(c, s)]["fell"] for s in seeds)
        lo, hi = wilson(ok, len(seeds))
        rates[c] = (ok / len(seeds), lo, hi)
        print(f"{c}: {ok}/{len(seeds)} recovered, Wilson 95 % [{lo:.2f}, {hi:.2f}]")
    only = {c: sum(not summaries[(c, s)]["fell"] and summaries[(o, s)]["fell"] for s in seeds)
            for c, o in [("proposed", "mpc"), ("mpc", "proposed")]}
    print(f"paired: only proposed recovers {only['proposed']}, only mpc {only['mpc']}")

    fig, ax = plt.subplots(figsize=(5, 4))
    for i, c in enumerate(controllers):
        rate, lo, hi = rates[c]
        ax.bar(i, rate, color="tab:blue" if c == "proposed" else "tab:orange")
        ax.errorbar(i, rate, yerr=[[rate - lo], [hi - rate]], color="k", capsize=6)
    ax.set_xticks(range(len(controllers)), controllers)
    ax.set(ylim=(0, 1.05), ylabel="recovered", title=f"push scenario, seeds 0-{len(seeds) - 1} (Wilson 95 %)")
    fig.tight_layout()
    os.makedirs(args.out, exist_ok=True)
    path = os.path.join(args.out, "push_study.png")
    fig.savefig(path, dpi=100)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
