#!/usr/bin/env python3
"""Fresh-process timing of `setloc locate --json SCENE` against other builds.

  scripts/fresh_process.py [--runs 5] [--args '--threads 1'] NAME=BINARY ... --scenes SCENE.json ...

Every run starts a new process; the builds alternate run by run. Per build: medians of the
wall time (time.perf_counter around the child), of its CPU time and page faults (wait4), of
stats.paving_ms (with its 95th percentile), and the wall time of `BINARY --version`, the
floor of a process that parses its arguments and exits.

A build may carry arguments of its own, after the binary in the same word, so that two
settings of one binary alternate in one run:

  scripts/fresh_process.py default=build/tools/setloc 't1=build/tools/setloc --threads 1' ...
"""
import argparse
import json
import os
import statistics
import subprocess
import time


def run(cmd):
    t = time.perf_counter()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    out = p.stdout.read()
    _, status, ru = os.wait4(p.pid, 0)
    wall = time.perf_counter() - t
    p.returncode = os.waitstatus_to_exitcode(status)
    return out, wall, ru.ru_utime + ru.ru_stime, ru.ru_minflt


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--args", default="")
    ap.add_argument("--scenes", nargs="+", required=True, help="one scene per JSON file")
    ap.add_argument("builds", nargs="+", help="NAME=BINARY")
    a = ap.parse_args()
    builds = [(name, spec.split()) for name, spec in (b.split("=", 1) for b in a.builds)]
    scenes = a.scenes
    extra = a.args.split()
    res = {name: {k: [] for k in ("wall", "cpu", "faults", "paving", "version")}
           for name, _ in builds}
    for _ in range(a.runs):
        for scene in scenes:
            for name, exe in builds:
                out, wall, cpu, faults = run([exe[0], "locate", "--json", scene] + exe[1:] + extra)
                r = res[name]
                r["wall"].append(wall)
                r["cpu"].append(cpu)
                r["faults"].append(faults)
                r["paving"].append(json.loads(out)["stats"]["paving_ms"])
                r["version"].append(run([exe[0], "--version"])[1])
    print("| build | wall | CPU | page faults | `stats.paving_ms` | its p95 | `--version` wall |")
    print("|---|---|---|---|---|---|---|")
    for name, _ in builds:
        r = res[name]
        med = statistics.median
        print(f"| {name} | {1e3 * med(r['wall']):.1f} ms | {1e3 * med(r['cpu']):.1f} ms "
              f"| {med(r['faults']):.0f} | {med(r['paving']):.2f} ms "
              f"| {statistics.quantiles(r['paving'], n=20)[-1]:.2f} ms "
              f"| {1e3 * med(r['version']):.1f} ms |")
    print(f"({len(scenes)} scenes x {a.runs} runs per build, medians)")


if __name__ == "__main__":
    main()
