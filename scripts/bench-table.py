#!/usr/bin/env python3
"""Turns `anthesis-bench --benchmark_format=json` output into the Markdown tables of
docs/BENCHMARKS.md: per benchmark its median time (the median aggregate when the run had
repetitions, else the median of its runs), its counters, the ratio against its baseline,
all from the same run, and at the end every target (docs/MODEL.md §15) with whether it is met.

Times are CPU time of the benchmark's thread, except for benchmarks registered with
UseRealTime (their names end in /real_time: the gardens, which run on several threads),
which are wall-clock time.

    scripts/bench-table.py bench.json [more.json ...]   (or the JSON on standard input)

Several files (runs of different filters) are read as one run; the header names each.
"""
import json
import re
import statistics
import sys

UNIT = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def load(streams):
    """name -> {"s": seconds per iteration, "real": bool, counters...}, median over runs."""
    contexts, benchmarks = [], []
    for stream in streams:
        data = json.load(stream)
        contexts.append(data["context"])
        benchmarks += data["benchmarks"]
    medians, runs = {}, {}
    for b in benchmarks:
        raw = b.get("run_name", b["name"])
        real = raw.endswith("/real_time")
        name = re.sub(r"/(iterations:\d+|real_time|min_time:[0-9.]+|repeats:\d+)", "", raw)
        if b.get("error_occurred"):
            medians[name] = {"error": b.get("error_message", "error"), "real": real}
            continue
        entry = {k: v for k, v in b.items() if isinstance(v, (int, float))}
        entry["s"] = b["real_time" if real else "cpu_time"] * UNIT[b.get("time_unit", "ns")]
        entry["real"] = real
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == "median":
                medians[name] = entry
        else:
            runs.setdefault(name, []).append(entry)
    for name, rs in runs.items():
        if name not in medians:
            keys = set.intersection(*(set(r) for r in rs))
            medians[name] = {
                k: (statistics.median(r[k] for r in rs) if k != "real" else rs[0][k]) for k in keys
            }
    return contexts, medians


class Results:
    def __init__(self, medians):
        self.m = medians

    def has(self, name):
        return name in self.m and "error" not in self.m[name]

    def s(self, name):
        return self.m[name]["s"] if self.has(name) else None

    def c(self, name, counter):
        return self.m[name].get(counter) if self.has(name) else None


def fmt(v, digits=2):
    if v is None:
        return "—"
    if isinstance(v, str):
        return v
    if abs(v) >= 1000:
        return f"{v:,.0f}"
    return f"{v:.{digits}f}"


def ratio(a, b):
    return a / b if a is not None and b else None


def numeric(cell):
    return re.fullmatch(r"[—\d.,]+( \S+)?", cell) is not None


def table(header, rows):
    """Numeric columns right-aligned, text ones (names, baselines, verdicts) left."""
    right = [i > 0 and all(numeric(row[i]) for row in rows) for i in range(len(header))]
    print("| " + " | ".join(header) + " |")
    print("|" + "|".join("---:" if r else "---" for r in right) + "|")
    for r in rows:
        print("| " + " | ".join(r) + " |")
    print()


def life_ms(r, n, ga):
    """A frame over the flower's whole life: the reference pass's mean of all 239 frames."""
    return r.c(f"frame/petals:{n}/ga:{ga}", "life_mean_ms")


# ---- the targets (MODEL.md §15): (what, value(results), "<=" or ">=", bound, unit) ---------
def tess(r, m):
    return r.c(f"tessellate/{m}/64", "time_per_vertex")


TARGETS = [
    ("`forward_difference/64` faster than `direct/64`",
     lambda r: ratio(tess(r, "direct"), tess(r, "forward_difference")), ">=", 4.0, "×"),
    ("`forward_difference/64` faster than `opensubdiv/64`",
     lambda r: ratio(tess(r, "opensubdiv"), tess(r, "forward_difference")), ">=", 4.0, "×"),
    ("`forward_difference/64` within 3× of `memory_write/64`",
     lambda r: ratio(tess(r, "forward_difference"), tess(r, "memory_write")), "<=", 3.0, "×"),
    ("`step/petal`", lambda r: r.s("step/petal") and r.s("step/petal") * 1e6, "<=", 10.0, "µs"),
    ("`frame/petals:13/ga:1` (life mean, one core)", lambda r: life_ms(r, 13, 1), "<=", 16.0,
     "ms"),
    ("`lifecycle/default`", lambda r: r.c("lifecycle/default", "seconds"), "<=", 1.0, "s"),
    ("linear growth: `frame/petals:89/ga:0` over `petals:13/ga:0`",
     lambda r: ratio(life_ms(r, 89, 0), life_ms(r, 13, 0)), "<=", 8.0, "×"),
    ("linear growth: `frame/petals:89/ga:1` over `petals:13/ga:1`",
     lambda r: ratio(life_ms(r, 89, 1), life_ms(r, 13, 1)), "<=", 8.0, "×"),
    ("`garden/flowers:100/threads:2` with the GA",
     lambda r: r.c("garden/flowers:100/threads:2", "fps"), ">=", 30.0, "fps"),
    ("`garden/flowers:100`: threads:2 over threads:1",
     lambda r: ratio(r.s("garden/flowers:100/threads:1"), r.s("garden/flowers:100/threads:2")),
     ">=", 1.7, "×"),
    ("`memory/history/default`: history per frame",
     lambda r: r.c("memory/history/default", "held_per_frame_KB"), "<=", 10.0, "KB"),
    ("`memory/history/10000`: a 10,000-frame history",
     lambda r: r.c("memory/history/10000", "history_MB"), "<=", 100.0, "MB"),
]


def main():
    contexts, medians = load([open(f) for f in sys.argv[1:]] or [sys.stdin])
    r = Results(medians)
    for ctx in contexts:
        print(f"Run {ctx['date']}, {ctx['num_cpus']} CPUs at {ctx.get('mhz_per_cpu')} MHz, "
              f"load average {', '.join(f'{x:.1f}' for x in ctx.get('load_avg', []))}.\n")

    # Tessellation (MODEL.md §2.6): time per vertex against forward differencing.
    rows = []
    for steps in (16, 64, 256):
        base = r.c(f"tessellate/forward_difference/{steps}", "time_per_vertex")
        for m in ("forward_difference", "direct", "de_casteljau", "opensubdiv", "memory_write"):
            v = r.c(f"tessellate/{m}/{steps}", "time_per_vertex")
            if v is not None:
                rows.append([f"`tessellate/{m}/{steps}`", fmt(v * 1e9), fmt(ratio(v, base))])
    if rows:
        print("### Tessellation\n")
        table(["benchmark", "ns per vertex", "× forward_difference"], rows)

    # One petal's step, and the kinematic frame.
    rows = []
    sym = r.s("physics/step/symplectic")
    for name in ("physics/step/symplectic", "step/petal"):
        if r.has(name):
            rows.append([f"`{name}`", fmt(r.s(name) * 1e6), fmt(ratio(r.s(name), sym)),
                         "symplectic step"])
    for n in (5, 13, 34, 89):
        name = f"kinematic/frame/{n}"
        if r.has(name):
            rows.append([f"`{name}`", fmt(r.s(name) * 1e6), "1.00", "kinematic frame"])
    if rows:
        print("### Physics\n")
        table(["benchmark", "µs", "× baseline", "baseline"], rows)

    # Collision tests on one petal pair, against one hull test.
    rows = []
    hull = r.s("collision/hull")
    for name in ("collision/hull", "collision/hierarchy", "collision/exact/24"):
        if r.has(name):
            rows.append([f"`{name}`", fmt(r.s(name) * 1e6), fmt(ratio(r.s(name), hull), 0),
                         "one hull test"])
    if rows:
        print("### Collision\n")
        table(["benchmark", "µs", "× baseline", "baseline"], rows)

    # Whole frames over the flower's life.
    rows = []
    for ga in (0, 1):
        for n in (5, 13, 34, 89):
            name = f"frame/petals:{n}/ga:{ga}"
            if name in medians and not r.has(name):
                rows.append([f"`{name}`", medians[name]["error"]] + ["—"] * 7)
                continue
            if not r.has(name):
                continue
            life = life_ms(r, n, ga)
            kin = r.s(f"kinematic/frame/{n}")
            rows.append([
                f"`{name}`", fmt(r.s(name) * 1e3), fmt(life), fmt(r.c(name, "worst_ms")),
                fmt(r.c(name, "ga_runs")), fmt(r.c(name, "sampled"), 0),
                fmt(ratio(life, life_ms(r, 13, ga))),
                fmt(ratio(life, life_ms(r, n, 0)) if ga else None),
                fmt(ratio(life * 1e-3, kin) if life is not None and kin else None, 0),
            ])
    if rows:
        print("### Frames\n")
        table(["benchmark", "ms (sampled mean)", "ms (life mean)", "worst ms", "GA runs / frame",
               "frames sampled", "× petals:13", "× ga:0", "× kinematic"], rows)

    # The default flower's life-cycle.
    name = "lifecycle/default"
    if r.has(name):
        print("### Life-cycle\n")
        table(["benchmark", "s", "frames per s", "peak heap MB", "process max RSS MB"],
              [[f"`{name}`", fmt(r.c(name, "seconds"), 3), fmt(r.c(name, "fps"), 0),
                fmt(r.c(name, "peak_heap_MB")), fmt(r.c(name, "process_max_rss_MB"), 0)]])

    # Gardens: wall-clock time, the speed-up of 2 threads over 1.
    rows = []
    for n in (1, 10, 100):
        for t in (1, 2):
            name = f"garden/flowers:{n}/threads:{t}"
            if name in medians and not r.has(name):
                rows.append([f"`{name}`", medians[name]["error"]] + ["—"] * 4)
            elif r.has(name):
                one = r.s(f"garden/flowers:{n}/threads:1")
                rows.append([f"`{name}`", fmt(r.s(name)), fmt(r.c(name, "fps"), 1),
                             fmt(r.c(name, "worst_ms"), 1), fmt(r.c(name, "contacts"), 0),
                             fmt(ratio(one, r.s(name)))])
    if rows:
        print("### Gardens\n")
        table(["benchmark", "s (wall)", "frames per s", "worst ms", "contacts",
               "× threads:1 (speed-up)"], rows)

    # The frame history.
    rows = []
    for name in ("memory/history/default", "memory/history/default/ga:1", "memory/history/10000"):
        if r.has(name):
            rows.append([f"`{name}`", fmt(r.c(name, "frames"), 0),
                         fmt(r.c(name, "held_per_frame_KB")),
                         fmt(r.c(name, "allocated_per_frame_KB")), fmt(r.c(name, "history_MB")),
                         fmt(r.c(name, "peak_heap_MB"))])
    if rows:
        print("### Memory\n")
        table(["benchmark", "frames", "held KB / frame", "allocated KB / frame", "history MB",
               "peak heap MB"], rows)

    rows = []
    for what, value, op, bound, unit in TARGETS:
        try:
            v = value(r)
        except (TypeError, KeyError):
            v = None
        if v is None:
            met = "not run"
        else:
            met = "yes" if (v <= bound if op == "<=" else v >= bound) else "**no**"
        rows.append([what, f"{op.replace('<=', '≤').replace('>=', '≥')} {bound:g} {unit}",
                     fmt(v) + (f" {unit}" if v is not None else ""), met])
    print("### Targets (issue 8)\n")
    table(["target", "goal", "measured", "met"], rows)


if __name__ == "__main__":
    main()
