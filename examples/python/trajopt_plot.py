"""Trajectory optimization from Python: the hopper of examples/trajopt, solved and plotted.

    PYTHONPATH=build/python python3 examples/python/trajopt_plot.py --out hopper_plot
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import cimpc  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--problem", default=os.path.join(HERE, "..", "trajopt", "hopper.yaml"))
    parser.add_argument("--quick", action="store_true", help="20 iterations instead of the file's budget")
    parser.add_argument("--out", default="trajopt_plot", help="output folder")
    args = parser.parse_args()

    config = cimpc.load_trajopt(args.problem)
    if args.quick:
        config.solver.max_iterations = 20
    solution = cimpc.solve_trajopt(config)
    stats = solution.stats
    print(f"{args.problem}: {solution.status} after {stats['num_iterations']} iterations, "
          f"cost {stats['initial_cost']:.4g} -> {stats['final_cost']:.4g}, {stats['solve_time_ms']:.1f} ms")

    problem = config.problem  # the knots' times: k dt, or the sums of time_steps (uneven knots)
    t = np.array([problem.knot_time(k) for k in range(solution.q.shape[0])])
    fig, axes = plt.subplots(3, 1, figsize=(7, 8), sharex=False)
    for i in range(solution.q.shape[1]):
        axes[0].plot(t, solution.q[:, i], label=f"q[{i}]")
    axes[0].set(xlabel="t [s]", ylabel="q", title="configuration")
    axes[0].legend(fontsize="small")
    forces = solution.contact_forces
    for s, name in enumerate(config.model.contact_sphere_names):
        axes[1].plot(t, forces[:, s, 2], label=name)
    axes[1].set(xlabel="t [s]", ylabel="normal force [N]", title="contact")
    if forces.shape[1]:
        axes[1].legend(fontsize="small")
    axes[2].semilogy(stats["iterations"]["iteration"], stats["iterations"]["cost"], marker=".")
    axes[2].set(xlabel="iteration", ylabel="cost", title="Gauss-Newton iterations")
    fig.tight_layout()
    os.makedirs(args.out, exist_ok=True)
    path = os.path.join(args.out, "trajopt.png")
    fig.savefig(path, dpi=100)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
