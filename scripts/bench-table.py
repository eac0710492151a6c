#!/usr/bin/env python3
"""Turns `anthesis-bench --benchmark_format=json` output (with repetitions) into the
Markdown table of docs/BENCHMARKS.md: median time per vertex and the ratio to forward
differencing at the same step count, all from the same run."""
import json
import sys

data = json.load(open(sys.argv[1]) if len(sys.argv) > 1 else sys.stdin)
ctx = data["context"]
print(f"Run {ctx['date']}, {ctx['num_cpus']} CPUs at {ctx.get('mhz_per_cpu')} MHz.\n")
medians = {}
for b in data["benchmarks"]:
    if b.get("aggregate_name", "median") == "median" and "time_per_vertex" in b:
        medians[b["run_name"]] = b["time_per_vertex"] * 1e9
print("| benchmark | ns per vertex (median) | × forward_difference |")
print("|---|---:|---:|")
methods = ["forward_difference", "direct", "de_casteljau", "opensubdiv", "memory_write"]
for steps in (16, 64, 256):
    base = medians.get(f"tessellate/forward_difference/{steps}")
    for m in methods:
        v = medians.get(f"tessellate/{m}/{steps}")
        if v is not None and base:
            print(f"| `tessellate/{m}/{steps}` | {v:.2f} | {v / base:.2f} |")

# Physics (issue "Physics"): per-step and per-frame times, each against its baseline.
times = {}
for b in data["benchmarks"]:
    if b.get("aggregate_name", "median") == "median":
        # CPU time: steadier than wall time when the machine is shared.
        times[b["run_name"]] = b["cpu_time"] * {"ns": 1e-3, "us": 1.0, "ms": 1e3}[b["time_unit"]]
if "physics/step/implicit" in times:
    print()
    print("| benchmark | µs (median) | × baseline | baseline |")
    print("|---|---:|---:|---|")
    base = times["physics/step/symplectic"]
    for name in ("physics/step/symplectic", "physics/step/implicit"):
        print(f"| `{name}` | {times[name]:.2f} | {times[name] / base:.2f} | symplectic step |")
    for n in (5, 21, 89):
        k, p = times.get(f"kinematic/frame/{n}"), times.get(f"physics/frame/{n}")
        if k and p:
            print(f"| `kinematic/frame/{n}` | {k:.2f} | 1.00 | kinematic frame |")
            print(f"| `physics/frame/{n}` | {p:.2f} | {p / k:.1f} | kinematic frame |")

# Collision (issue "Collision"): hull test vs exact test per petal pair; frame times.
if "collision/hull" in times:
    print()
    print("| benchmark | µs (median CPU) | × baseline | baseline |")
    print("|---|---:|---:|---|")
    hull = times["collision/hull"]
    for name in ("collision/hull", "collision/hierarchy", "collision/exact/24"):
        if name in times:
            print(f"| `{name}` | {times[name]:.2f} | {times[name] / hull:.0f} | one hull test |")
    for n in (5, 13):
        base, avoid = times.get(f"frame/physics/{n}"), times.get(f"frame/avoiding/{n}")
        if base and avoid:
            print(f"| `frame/physics/{n}` | {base:.0f} | 1.0 | frame without avoidance |")
            print(f"| `frame/avoiding/{n}` | {avoid:.0f} | {avoid / base:.1f} | frame without avoidance |")
