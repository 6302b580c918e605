"""Call overhead of the Python module: cimpc.rnea on Achilles from Python against the same
rnea timed in C++ (inside the module, and the Google Benchmark BM_Rnea of
cimpc_bench_dynamics), in one run. Writes Google Benchmark JSON.

    bash scripts/bench.sh python          # builds both, pins to core 0, writes bench-python.json
"""
import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import time
import timeit

import numpy as np

import cimpc


def python_rnea_seconds(model, data, q, v, a, calls, repetitions):
    rnea = cimpc.rnea
    timer = timeit.Timer(lambda: rnea(model, data, q, v, a))
    empty = timeit.Timer(lambda: None)  # the lambda's own call, not the binding's
    per_call = []
    for _ in range(repetitions):
        per_call.append((timer.timeit(calls) - empty.timeit(calls)) / calls)
    return per_call


def cpp_in_module_seconds(model, data, q, v, a, calls, repetitions):
    return [cimpc._cimpc._time_rnea_in_cpp(model, data, q, v, a, calls)[0] for _ in range(repetitions)]


def google_benchmark_rnea(binary, repetitions):
    done = subprocess.run([binary, "--benchmark_filter=^BM_Rnea$", f"--benchmark_repetitions={repetitions}",
                           "--benchmark_format=json"], capture_output=True, text=True, check=True)
    runs = [b for b in json.loads(done.stdout)["benchmarks"] if b.get("run_type") == "iteration"]
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
    return [b["real_time"] * scale[b["time_unit"]] for b in runs], runs[0]["iterations"]


def entry(name, seconds, iterations, **counters):
    median = statistics.median(seconds)
    return {"name": name, "run_name": name, "run_type": "aggregate", "aggregate_name": "median",
            "repetitions": len(seconds), "iterations": iterations, "real_time": median * 1e9, "cpu_time": median * 1e9,
            "time_unit": "ns", "min_ns": min(seconds) * 1e9, "max_ns": max(seconds) * 1e9, **counters}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cpp-benchmark", help="cimpc_bench_dynamics (its BM_Rnea joins the table)")
    parser.add_argument("--calls", type=int, default=200000)
    parser.add_argument("--repetitions", type=int, default=5)
    parser.add_argument("--out", default="bench-python.json")
    args = parser.parse_args()

    model = cimpc.load_urdf(cimpc.ACHILLES_URDF)
    data = cimpc.Data(model)
    rng = np.random.default_rng(0)
    q = cimpc.random_configuration(model, 0)
    v, a = rng.standard_normal(model.nv), rng.standard_normal(model.nv)

    python = python_rnea_seconds(model, data, q, v, a, args.calls, args.repetitions)
    in_module = cpp_in_module_seconds(model, data, q, v, a, args.calls, args.repetitions)
    overhead = statistics.median(python) - statistics.median(in_module)
    benchmarks = [entry("BM_PythonRnea/achilles", python, args.calls, overhead_ns=overhead * 1e9),
                  entry("BM_ModuleRnea/achilles", in_module, args.calls)]
    if args.cpp_benchmark:
        benchmarks.append(entry("BM_Rnea", *google_benchmark_rnea(args.cpp_benchmark, args.repetitions)))
    result = {"context": {"date": time.strftime("%Y-%m-%dT%H:%M:%S%z"), "host_name": platform.node(),
                          "executable": sys.executable, "python": platform.python_version(),
                          "cimpc": cimpc.__version__, "calls_per_repetition": args.calls},
              "benchmarks": benchmarks}
    with open(args.out, "w") as f:
        json.dump(result, f, indent=2)
        f.write("\n")
    for b in benchmarks:
        extra = f"  (binding overhead {b['overhead_ns']:.0f} ns per call)" if "overhead_ns" in b else ""
        print(f"{b['name']:<28} {b['real_time']:9.1f} ns  [{b['min_ns']:.1f}, {b['max_ns']:.1f}]{extra}")
    print(f"wrote {os.path.abspath(args.out)}")


if __name__ == "__main__":
    main()
