#!/usr/bin/python3
"""Seed tables: N seeds x modes x worlds through haptic_exploration_mission, one table.

usage: scripts/evaluate.py --mission build/core/bin/haptic_exploration_mission --out DIR
           [--worlds arena_indoor,outdoor_terrains] [--modes proposed,baseline,frontier]
           [--seeds 20 | --seed-list 1,5,9] [--max-sim-time WORLD=S,...] [--jobs N]
           [--descriptor ab|hist] [--config PATH]
       scripts/evaluate.py --tabulate --out DIR     (tables and plot of the runs in DIR only)

Each run goes to DIR/<world>/<mode>_seed<N>/ (report.json, figures, mission.log); a run whose
report.json is already there is not run again, so an interrupted evaluation resumes, and several
evaluate.py processes may share one DIR (each run is claimed by one of them). Up to
--jobs missions run at once (default: the number of cores); their real-time factors are then
those of a shared machine. Writes DIR/evaluation.md (per world and mode: mean [min, max] over
the seeds of the explored fraction, sections, unresolved cells, sim time, time to 90 % and 99 %
of the reachable floor, path length, haptic samples and real-time factor; the finish reasons;
the first section's time to 90 %; per object of the proposed runs, what was learned; where the
unresolved cells lie), DIR/runs.csv (one row per run) and DIR/coverage.png
(explored fraction of the reachable floor vs sim time, every run and each mode's mean: the
Explore-Bench coverage curves). Exit status 1 if a mission failed (its log is named).
"""
import argparse
import concurrent.futures
import csv
import json
import math
import os
import subprocess
import sys

DEFAULT_MAX_SIM_TIME_S = {"arena_indoor": 2400.0, "outdoor_terrains": 1800.0}
FALLBACK_MAX_SIM_TIME_S = 2400.0
MODE_COLOURS = {"proposed": "tab:green", "baseline": "tab:red", "frontier": "tab:blue"}


def parse_args():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mission", help="the haptic_exploration_mission executable")
    ap.add_argument("--out", required=True)
    ap.add_argument("--worlds", default="arena_indoor,outdoor_terrains")
    ap.add_argument("--modes", default="proposed,baseline,frontier")
    group = ap.add_mutually_exclusive_group()
    group.add_argument("--seeds", type=int, default=20, help="run seeds 1..N (default 20)")
    group.add_argument("--seed-list", help="comma-separated seeds instead of 1..N")
    ap.add_argument("--max-sim-time", default="",
                    help="WORLD=SECONDS,... (defaults: arena_indoor=2400, outdoor_terrains=1800)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--descriptor", choices=["ab", "hist"],
                    help="passed to the tool (default: the world's, A^hist outdoors)")
    ap.add_argument("--config", help="passed to the tool")
    ap.add_argument("--tabulate", action="store_true", help="only tabulate the runs in --out")
    args = ap.parse_args()
    if args.tabulate == (args.mission is not None):
        ap.error("give either --mission (run, then tabulate) or --tabulate")
    if args.jobs < 1:
        ap.error(f"--jobs must be >= 1, got {args.jobs}")
    if args.seed_list is not None:
        try:
            args.seed_values = [int(s) for s in args.seed_list.split(",") if s.strip()]
        except ValueError:
            ap.error(f"--seed-list must be integers separated by commas, got '{args.seed_list}'")
    else:
        if args.seeds < 1:
            ap.error(f"--seeds must be >= 1, got {args.seeds}")
        args.seed_values = list(range(1, args.seeds + 1))
    args.world_list = [w for w in args.worlds.split(",") if w.strip()]
    args.mode_list = [m for m in args.modes.split(",") if m.strip()]
    for m in args.mode_list:
        if m not in MODE_COLOURS:
            ap.error(f"--modes: unknown mode '{m}' (proposed, baseline, frontier)")
    args.max_sim_time_s = dict(DEFAULT_MAX_SIM_TIME_S)
    for item in filter(None, args.max_sim_time.split(",")):
        world, sep, value = item.partition("=")
        try:
            seconds = float(value)
        except ValueError:
            seconds = float("nan")
        if not sep or not world or not seconds > 0:
            ap.error(f"--max-sim-time: expected WORLD=SECONDS with SECONDS > 0, got '{item}'")
        args.max_sim_time_s[world] = seconds
    return args


def run_dir(out, world, mode, seed):
    return os.path.join(out, os.path.basename(world).removesuffix(".yaml"), f"{mode}_seed{seed}")


def read_report(directory):
    path = os.path.join(directory, "report.json")
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, json.JSONDecodeError):
        return None


def claim(directory):
    """True if this process may run the mission in directory: it created the claim file, or the
    process that had claimed it is gone. Several evaluate.py runs can then share one --out."""
    path = os.path.join(directory, "claimed_by_pid")
    for _ in range(2):
        try:
            fd = os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
        except FileExistsError:
            try:
                with open(path) as f:
                    os.kill(int(f.read().strip() or 0), 0)
                return False  # its owner still runs
            except (ProcessLookupError, ValueError):
                os.remove(path)  # a stale claim of an interrupted run
                continue
            except PermissionError:
                return False
        with os.fdopen(fd, "w") as f:
            f.write(str(os.getpid()))
        return True
    return False


def run_one(args, world, mode, seed):
    """Runs one mission unless its report exists or another evaluate.py runs it; returns
    (directory, error or None)."""
    directory = run_dir(args.out, world, mode, seed)
    if read_report(directory) is not None:
        return directory, None
    os.makedirs(directory, exist_ok=True)
    if not claim(directory):
        return directory, None
    max_sim = args.max_sim_time_s.get(world, FALLBACK_MAX_SIM_TIME_S)
    cmd = [args.mission, "--world", world, "--mode", mode, "--seed", str(seed),
           "--max-sim-time", f"{max_sim:g}", "--out", directory, "--progress", "300"]
    if args.descriptor:
        cmd += ["--descriptor", args.descriptor]
    if args.config:
        cmd += ["--config", args.config]
    log_path = os.path.join(directory, "mission.log")
    with open(log_path, "w") as log:
        rc = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT).returncode
    os.remove(os.path.join(directory, "claimed_by_pid"))
    if rc != 0 or read_report(directory) is None:
        return directory, f"exit status {rc}, see {log_path}"
    return directory, None


def time_to_fraction(series, area_key, reachable_m2, fraction, index=None):
    """First sim time at which the explored floor reaches fraction x reachable, or None."""
    if not reachable_m2 or reachable_m2 <= 0:
        return None
    for s in series:
        value = s.get(area_key)
        if index is not None:
            value = value[index] if value and len(value) > index else None
        if value is not None and value >= fraction * reachable_m2 - 1e-9:
            return s["sim_time_s"]
    return None


def run_row(world, report):
    series = report.get("series", [])
    reachable = report.get("reachable_area_m2")
    sections = report.get("sections") or []
    first = sections[0] if sections else None
    return {
        "world": world,
        "mode": report["mode"],
        "seed": report["seed"],
        "explored_fraction": report.get("explored_fraction"),
        "sections_explored": len(report.get("sections_explored") or []),
        "sections_total": len(sections),
        "finished_reason": report.get("finished_reason"),
        "unresolved_obstacle_cells": report.get("unresolved_obstacle_cells"),
        "sim_time_s": report.get("sim_time_s"),
        "t90_s": time_to_fraction(series, "explored_area_m2", reachable, 0.90),
        "t99_s": time_to_fraction(series, "explored_area_m2", reachable, 0.99),
        "first_section": first["name"] if first else None,
        "first_section_t90_s": time_to_fraction(series, "section_explored_m2",
                                                first["reachable_area_m2"], 0.90, 0)
        if first else None,
        "path_length_m": report.get("path_length_m"),
        "haptic_samples": report.get("haptic_samples"),
        "real_time_factor": report.get("real_time_factor"),
        "wall_time_s": report.get("wall_time_s"),
        # Where the unresolved cells lie (reports without the split leave these empty).
        "unresolved_on_objects": sum(o.get("unresolved_cells", 0)
                                     for o in report.get("objects") or [])
        if "unresolved_on_walls" in report else None,
        "unresolved_on_walls": report.get("unresolved_on_walls"),
        "unresolved_elsewhere": report.get("unresolved_elsewhere"),
        "unresolved_outside_sections": report.get("unresolved_outside_sections"),
    }


def stats(values, fmt):
    """'mean [min, max]' over the values that are not None, with 'k/N' when some are None."""
    present = [v for v in values if v is not None and not (isinstance(v, float) and math.isnan(v))]
    if not present:
        return "never"
    mean = sum(present) / len(present)
    text = f"{fmt(mean)} [{fmt(min(present))}, {fmt(max(present))}]"
    if len(present) < len(values):
        text += f", {len(present)}/{len(values)} runs"
    return text


def summary_table(rows, worlds, modes):
    header = ("| world | mode | runs | explored [%] | sections | finish reasons | unresolved cells "
              "| sim time [s] | t(90 %) [s] | t(99 %) [s] | first section t(90 %) [s] "
              "| path [m] | haptic samples | real-time factor |")
    lines = [header, "|" + "---|" * (header.count("|") - 1)]
    for world in worlds:
        for mode in modes:
            rs = [r for r in rows if r["world"] == world and r["mode"] == mode]
            if not rs:
                continue
            reasons = {}
            for r in rs:
                reasons[r["finished_reason"]] = reasons.get(r["finished_reason"], 0) + 1
            reason_text = ", ".join(f"{k} {v}" for k, v in sorted(reasons.items()))
            sections = stats([r["sections_explored"] for r in rs], lambda v: f"{v:.1f}")
            total = max(r["sections_total"] for r in rs)
            lines.append(
                f"| {world} | {mode} | {len(rs)} "
                f"| {stats([100 * r['explored_fraction'] for r in rs], lambda v: f'{v:.1f}')} "
                f"| {sections} of {total} | {reason_text} "
                f"| {stats([r['unresolved_obstacle_cells'] for r in rs], lambda v: f'{v:.0f}')} "
                f"| {stats([r['sim_time_s'] for r in rs], lambda v: f'{v:.0f}')} "
                f"| {stats([r['t90_s'] for r in rs], lambda v: f'{v:.0f}')} "
                f"| {stats([r['t99_s'] for r in rs], lambda v: f'{v:.0f}')} "
                f"| {stats([r['first_section_t90_s'] for r in rs], lambda v: f'{v:.0f}')} "
                f"| {stats([r['path_length_m'] for r in rs], lambda v: f'{v:.0f}')} "
                f"| {stats([r['haptic_samples'] for r in rs], lambda v: f'{v:.0f}')} "
                f"| {stats([r['real_time_factor'] for r in rs], lambda v: f'{v:.1f}')} |")
    return "\n".join(lines) + "\n"


def objects_table(reports, worlds):
    """Per world and object, over the proposed runs: what the learned model says at the end."""
    header = ("| world | object | kind | design force [N] | runs probing it | measured force [N] "
              "| predicted force [N] | predicted passable [%] | entropy [nat] "
              "| unresolved cells |")
    lines = [header, "|" + "---|" * (header.count("|") - 1)]
    for world in worlds:
        runs = [r for w, r in reports if w == world and r["mode"] == "proposed"]
        names = []
        for r in runs:
            for o in r.get("objects") or []:
                if o["name"] not in names:
                    names.append(o["name"])
        for name in names:
            objs = [o for r in runs for o in r.get("objects") or [] if o["name"] == name]
            probed = [o for o in objs if o.get("haptic_cells")]
            design = objs[0].get("push_force_N")
            lines.append(
                f"| {world} | {name} | {objs[0]['kind']} "
                f"| {'-' if design is None else f'{design:g}'} | {len(probed)} of {len(objs)} "
                f"| {stats([o.get('mean_haptic_force_N') for o in probed], lambda v: f'{v:.2f}')} "
                f"| {stats([o.get('mean_predicted_force_N') for o in objs], lambda v: f'{v:.2f}')} "
                f"| {stats([100 * o['traversable_fraction'] for o in objs if o.get('predicted_cells')], lambda v: f'{v:.0f}')} "
                f"| {stats([o.get('mean_entropy_nat') for o in objs], lambda v: f'{v:.2f}')} "
                f"| {stats([o.get('unresolved_cells') for o in objs], lambda v: f'{v:.0f}')} |")
    return "\n".join(lines) + "\n"


def unresolved_table(rows, worlds):
    """Per world, over the proposed runs: where the unresolved apparent-obstacle cells lie."""
    header = ("| world | runs | unresolved cells | on objects | on walls "
              "| elsewhere, inside a section | elsewhere, outside every section |")
    lines = [header, "|" + "---|" * (header.count("|") - 1)]
    for world in worlds:
        rs = [r for r in rows if r["world"] == world and r["mode"] == "proposed"
              and r["unresolved_outside_sections"] is not None]
        if not rs:
            continue
        fmt = lambda v: f"{v:.0f}"
        lines.append(
            f"| {world} | {len(rs)} | {stats([r['unresolved_obstacle_cells'] for r in rs], fmt)} "
            f"| {stats([r['unresolved_on_objects'] for r in rs], fmt)} "
            f"| {stats([r['unresolved_on_walls'] for r in rs], fmt)} "
            f"| {stats([r['unresolved_elsewhere'] - r['unresolved_outside_sections'] for r in rs], fmt)} "
            f"| {stats([r['unresolved_outside_sections'] for r in rs], fmt)} |")
    return "\n".join(lines) + "\n" if len(lines) > 2 else ""


def coverage_plot(out, reports, worlds, modes):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("python3-matplotlib missing: no coverage.png", file=sys.stderr)
        return None
    fig, axes = plt.subplots(1, len(worlds), figsize=(6.5 * len(worlds), 4.5), squeeze=False)
    for ax, world in zip(axes[0], worlds):
        for mode in modes:
            runs = [r for w, r in reports if w == world and r["mode"] == mode]
            if not runs:
                continue
            colour = MODE_COLOURS[mode]
            end = max(r["sim_time_s"] for r in runs)
            grid = [end * i / 400 for i in range(401)]
            mean = [0.0] * len(grid)
            for r in runs:
                reachable = r.get("reachable_area_m2") or 1.0
                t = [s["sim_time_s"] for s in r["series"]]
                f = [s["explored_area_m2"] / reachable for s in r["series"]]
                ax.plot(t, f, color=colour, alpha=0.15, lw=0.8)
                j = 0
                for i, g in enumerate(grid):  # the explored floor holds after a run ends
                    while j + 1 < len(t) and t[j + 1] <= g:
                        j += 1
                    mean[i] += (f[j] if t and t[0] <= g else 0.0) / len(runs)
            ax.plot(grid, mean, color=colour, lw=2.2, label=f"{mode} (mean of {len(runs)})")
        ax.axhline(1.0, color="grey", ls="--", lw=0.8)
        ax.set_title(world)
        ax.set_xlabel("sim time [s]")
        ax.set_ylabel("explored fraction of the reachable floor")
        ax.set_ylim(0, 1.05)
        ax.legend(loc="lower right")
    fig.tight_layout()
    path = os.path.join(out, "coverage.png")
    fig.savefig(path, dpi=110)
    return path


def collect(out):
    """(world, report) of every run under out, in a stable order."""
    found = []
    for world in sorted(os.listdir(out)):
        world_dir = os.path.join(out, world)
        if not os.path.isdir(world_dir):
            continue
        for name in sorted(os.listdir(world_dir)):
            report = read_report(os.path.join(world_dir, name))
            if report is not None:
                found.append((world, report))
    return found


def main():
    args = parse_args()
    os.makedirs(args.out, exist_ok=True)
    failures = []
    if args.mission:
        if not os.access(args.mission, os.X_OK):
            sys.exit(f"--mission: '{args.mission}' is not an executable file")
        jobs = [(w, m, s) for w in args.world_list for m in args.mode_list
                for s in args.seed_values]
        print(f"{len(jobs)} missions, {args.jobs} at a time, into {args.out}", flush=True)
        with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
            futures = {pool.submit(run_one, args, *job): job for job in jobs}
            for done, future in enumerate(concurrent.futures.as_completed(futures), 1):
                directory, error = future.result()
                if error:
                    failures.append(f"{directory}: {error}")
                print(f"[{done}/{len(jobs)}] {directory}: {error or 'done'}", flush=True)
    reports = collect(args.out)
    if not reports:
        sys.exit(f"no report.json under {args.out}")
    worlds = sorted({w for w, _ in reports})
    modes = [m for m in MODE_COLOURS if any(r["mode"] == m for _, r in reports)]
    rows = sorted((run_row(w, r) for w, r in reports),
                  key=lambda r: (r["world"], modes.index(r["mode"]), r["seed"]))
    with open(os.path.join(args.out, "runs.csv"), "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        writer.writeheader()
        writer.writerows(rows)
    table = summary_table(rows, worlds, modes)
    text = ("Mean [min, max] over the seeds; a time is over the runs that reached it (k/N runs "
            "when not all did). t(90 %), t(99 %): first sim time with that share of the "
            "reachable floor explored; first section: the world's first section alone.\n\n" +
            table + "\nProposed mode, per world object at the end (mean [min, max] over the runs; "
            "measured: the haptic cells' fused force, over the runs that probed the object):\n\n" +
            objects_table(reports, worlds))
    where = unresolved_table(rows, worlds)
    if where:
        text += ("\nProposed mode, where the unresolved cells lie at the end (mean [min, max] over "
                 "the runs): on an object's footprint (grown by one cell; the objects' own column "
                 "above), on a wall's (the arena's walls, the meadow's fence), or on neither, "
                 "inside a section or outside every one:\n\n" + where)
    with open(os.path.join(args.out, "evaluation.md"), "w") as f:
        f.write(text)
    print(table)
    plot = coverage_plot(args.out, reports, worlds, modes)
    if plot:
        print("wrote", plot)
    if failures:
        print("failed missions:\n  " + "\n  ".join(failures), file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
