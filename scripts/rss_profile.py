#!/usr/bin/env python3
"""Runs a headless mission (build/core/bin/haptic_exploration_mission) and records its resident
memory over time: VmRSS from /proc/<pid>/status at every progress line the tool prints (one per
--progress seconds of sim time) and every --sample-wall seconds of wall time in between.

    scripts/rss_profile.py --csv rss.csv -- --world outdoor_terrains --seed 3 \\
        --max-sim-time 3000 --out /tmp/rss_mission

Everything after `--` goes to the mission tool (--out is required by it). The CSV has one row a
sample: wall_s, sim_s (latest progress line), explored_m2, rss_mb. The summary printed at the
end gives RSS at every tenth of the sim time, the peak, and the growth rate over the last half of
the run (MB per 1000 s of sim time and per wall minute), which is ~0 when memory is bounded.
"""
import argparse
import csv
import os
import re
import subprocess
import sys
import threading
import time

PROGRESS = re.compile(r"^\s*t=\s*([0-9.]+) s\s+explored\s+([0-9.]+) m\^2")


def rss_mb(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        return None
    return None


def slope(rows, key_x, key_y):
    n = len(rows)
    if n < 2:
        return float("nan")
    mx = sum(r[key_x] for r in rows) / n
    my = sum(r[key_y] for r in rows) / n
    sxx = sum((r[key_x] - mx) ** 2 for r in rows)
    if sxx == 0:
        return float("nan")
    return sum((r[key_x] - mx) * (r[key_y] - my) for r in rows) / sxx


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tool", default=os.path.join(here, "..", "build", "core", "bin",
                                                       "haptic_exploration_mission"))
    parser.add_argument("--csv", required=True, help="where to write the samples")
    parser.add_argument("--sample-wall", type=float, default=5.0,
                        help="wall seconds between samples between progress lines (default 5)")
    parser.add_argument("--log", help="copy of the tool's output (default: not kept)")
    parser.add_argument("mission_args", nargs=argparse.REMAINDER)
    args = parser.parse_args()
    mission_args = args.mission_args[1:] if args.mission_args[:1] == ["--"] else args.mission_args
    if "--progress" not in mission_args:
        mission_args += ["--progress", "30"]

    start = time.monotonic()
    proc = subprocess.Popen([args.tool] + mission_args, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, bufsize=1)
    rows = []
    state = {"sim": 0.0, "explored": 0.0}
    lock = threading.Lock()

    def sample():
        rss = rss_mb(proc.pid)
        if rss is None:
            return
        with lock:
            rows.append({"wall_s": time.monotonic() - start, "sim_s": state["sim"],
                         "explored_m2": state["explored"], "rss_mb": rss})

    def poll():
        while proc.poll() is None:
            sample()
            time.sleep(args.sample_wall)

    poller = threading.Thread(target=poll, daemon=True)
    poller.start()
    log = open(args.log, "w") if args.log else None
    for line in proc.stdout:
        if log:
            log.write(line)
            log.flush()
        m = PROGRESS.match(line)
        if m:
            with lock:
                state["sim"] = float(m.group(1))
                state["explored"] = float(m.group(2))
            sample()
            print(f"sim {state['sim']:7.0f} s  wall {time.monotonic() - start:7.0f} s  "
                  f"rss {rows[-1]['rss_mb'] if rows else float('nan'):7.1f} MB  "
                  f"explored {state['explored']:6.1f} m^2", flush=True)
        elif not line.startswith("  t="):
            sys.stdout.write(line)
    code = proc.wait()
    poller.join()
    if log:
        log.close()

    with open(args.csv, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["wall_s", "sim_s", "explored_m2", "rss_mb"])
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.2f}" if isinstance(v, float) else v) for k, v in r.items()})

    if not rows:
        print("no samples", file=sys.stderr)
        return 1
    end_sim = max(r["sim_s"] for r in rows)
    print(f"\n{'sim_s':>7} {'wall_s':>7} {'explored_m2':>11} {'rss_mb':>7}")
    for k in range(11):
        target = end_sim * k / 10.0
        r = min(rows, key=lambda r: (abs(r["sim_s"] - target), r["wall_s"]))
        print(f"{r['sim_s']:7.0f} {r['wall_s']:7.0f} {r['explored_m2']:11.1f} {r['rss_mb']:7.1f}")
    peak = max(rows, key=lambda r: r["rss_mb"])
    late = [r for r in rows if r["sim_s"] >= end_sim / 2]
    print(f"peak {peak['rss_mb']:.1f} MB at sim {peak['sim_s']:.0f} s; last half: "
          f"{1000 * slope(late, 'sim_s', 'rss_mb'):+.2f} MB per 1000 s sim, "
          f"{60 * slope(late, 'wall_s', 'rss_mb'):+.3f} MB per wall minute; "
          f"explored {late[0]['explored_m2']:.1f} -> {late[-1]['explored_m2']:.1f} m^2; "
          f"tool exit {code}")
    return code


if __name__ == "__main__":
    sys.exit(main())
