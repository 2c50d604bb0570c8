#!/usr/bin/python3
"""Runs haptic_exploration_mission over several seeds in both modes and compares them.

usage: scripts/compare_missions.py --mission build/core/bin/haptic_exploration_mission
           [--world arena_indoor] [--seeds 1,2,3,4,5] [--max-sim-time 2400] --out DIR
       scripts/compare_missions.py --reports RUN_DIR_OR_REPORT_JSON... --out DIR
           (compares reports written before: by the tool, or by escape_mission.launch
            report_dir:=, e.g. scripts/demo.sh's out/escape_mission/proposed and .../baseline)

Writes DIR/<mode>_seed<N>/ (each run's report and figures), DIR/comparison.md (one table) and
DIR/comparison.png (explored area vs time, every run). Needs Debian's python3-matplotlib.
"""
import argparse
import json
import os
import subprocess
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mission")
    ap.add_argument("--reports", nargs="+", help="existing report.json files or their folders")
    ap.add_argument("--world", default="arena_indoor")
    ap.add_argument("--seeds", default="1,2,3,4,5")
    ap.add_argument("--max-sim-time", default="2400")
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    try:
        seeds = [int(s) for s in args.seeds.split(",") if s.strip()]
    except ValueError:
        sys.exit(f"--seeds must be integers separated by commas, got '{args.seeds}'")
    if (args.mission is None) == (args.reports is None):
        sys.exit("give either --mission (run the missions) or --reports (compare existing ones)")
    os.makedirs(args.out, exist_ok=True)
    rows = []
    for path in args.reports or []:
        if os.path.isdir(path):
            path = os.path.join(path, "report.json")
        with open(path) as f:
            rows.append(json.load(f))
    if rows:
        seeds = sorted({r["seed"] for r in rows})
        args.world = ", ".join(sorted({r["world"] for r in rows}))
        args.seeds = ",".join(str(s) for s in seeds)
    for mode in ("proposed", "baseline") if args.mission else ():
        for seed in seeds:
            run_dir = os.path.join(args.out, f"{mode}_seed{seed}")
            cmd = [args.mission, "--world", args.world, "--mode", mode, "--seed", str(seed),
                   "--max-sim-time", args.max_sim_time, "--out", run_dir, "--progress", "600"]
            print("running:", " ".join(cmd), flush=True)
            subprocess.run(cmd, check=True)
            with open(os.path.join(run_dir, "report.json")) as f:
                rows.append(json.load(f))
    lines = ["| mode | seed | driver | explored [%] | explored [m^2] | sections | haptic samples | "
             "finished | sim time [s] | wall time [s] |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['mode']} | {r['seed']} | {r.get('driver', 'mission_tool')} | "
                     f"{100 * r['explored_fraction']:.1f} | "
                     f"{r['explored_area_m2']:.1f} | {len(r['sections_explored'])} | "
                     f"{r['haptic_samples']} | {r['finished_reason']} | {r['sim_time_s']:.0f} | "
                     f"{r['wall_time_s']:.1f} |")
    table = "\n".join(lines) + "\n"
    with open(os.path.join(args.out, "comparison.md"), "w") as f:
        f.write(table)
    print(table)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("python3-matplotlib missing: no comparison.png", file=sys.stderr)
        return
    fig, ax = plt.subplots(figsize=(8, 4.5))
    labelled = set()
    for r in rows:
        t = [s["sim_time_s"] for s in r["series"]]
        a = [s["explored_area_m2"] for s in r["series"]]
        ax.plot(t, a, color="tab:green" if r["mode"] == "proposed" else "tab:red", alpha=0.7,
                label=None if r["mode"] in labelled else r["mode"])
        labelled.add(r["mode"])
    ax.axhline(rows[0]["reachable_area_m2"], color="grey", ls="--", label="reachable floor")
    ax.set_xlabel("sim time [s]")
    ax.set_ylabel("explored area [m$^2$]")
    ax.set_title(f"{args.world}: proposed vs baseline over seeds {args.seeds}")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "comparison.png"), dpi=110)


if __name__ == "__main__":
    main()
