#!/usr/bin/python3
"""kill -9 loop over the three saves: the elevation map, the haptic file and the terrain state.

For each kind the driver (build/.../test/save_kill_driver) saves states 0, 1, 2, 3, 0, ... in one
folder for ever, printing "saved <i>" after each completed save. It is killed with SIGKILL at a
random instant, the folder is copied aside as it was at the kill, and the driver is started again
in the same folder (so its first save also meets what the killed one left behind). At the end one
check per kind loads every copy and names the state each part came from:
  old    = the last save the driver reported complete
  new    = the save it was in (completed but not yet reported, or committed but not finished)
  mixed  = parts of two different states (a map of one save with haptic cells of another)
  broken = nothing loads, or a state that is neither old nor new
The script also counts the files in the folder other than the kind's own (temporary ".partial"
files, "<state>.new") after each kill and reports the largest number seen: killed saves must not
pile up. Exit status 1 if any outcome is mixed or broken or leftovers accumulate.

usage: scripts/kill_loop_test.py [--kills N] [--build DIR] [--seed S] [--max-delay-s T]
                                 [--kinds map,haptic,state]
"""
import argparse
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time

STATES = 4
OWN_FILES = {"map": {"map.bin"}, "haptic": {"haptic.txt"},
             "state": {"state.map", "state.map.haptic"}}


def run_kind(driver, kind, kills, rng, max_delay_s, work):
    folder = os.path.join(work, kind)
    os.makedirs(folder)
    # A first complete save, so that there always is an old state.
    last_done = None
    proc = subprocess.Popen([driver, "save", kind, folder, "0"], stdout=subprocess.PIPE,
                            text=True)
    for line in proc.stdout:
        if line.startswith("saved"):
            last_done = int(line.split()[1])
            break
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    # The kill may come after a save completed and before its line: that save is the new one.
    snapshots = []
    max_leftovers = 0
    for k in range(kills):
        start = (last_done + 1) % STATES
        proc = subprocess.Popen([driver, "save", kind, folder, str(start)],
                                stdout=subprocess.PIPE, text=True)
        if proc.stdout.readline().strip() != "ready":
            raise SystemExit("driver did not start: " + " ".join(proc.args))
        time.sleep(rng.uniform(0.0, max_delay_s))
        os.kill(proc.pid, signal.SIGKILL)
        out, _ = proc.communicate()
        done = [int(x.split()[1]) for x in out.splitlines() if x.startswith("saved")]
        old = done[-1] if done else last_done
        snap = os.path.join(work, "%s_%04d" % (kind, k))
        shutil.copytree(folder, snap)
        leftovers = sorted(set(os.listdir(folder)) - OWN_FILES[kind])
        max_leftovers = max(max_leftovers, len(leftovers))
        snapshots.append((snap, old, (old + 1) % STATES, len(done), leftovers))
        last_done = old
    counts = {"old": 0, "new": 0, "mixed": 0, "broken": 0, "between": 0}
    details = []
    checked = subprocess.run([driver, "check", kind] + [s[0] for s in snapshots],
                             stdout=subprocess.PIPE, text=True, check=True).stdout.splitlines()
    if len(checked) != len(snapshots):
        raise SystemExit("check printed %d lines for %d copies" % (len(checked), len(snapshots)))
    for (snap, old, new, _, left), line in zip(snapshots, checked):
        words = line.split()
        if words[0] == "broken":
            counts["broken"] += 1
            details.append("%s: %s" % (snap, line))
            continue
        m, h = int(words[1]), int(words[3])
        if m != h:
            counts["mixed"] += 1
            details.append("%s: map of state %d, haptic part of state %d" % (snap, m, h))
        elif m == old:
            counts["old"] += 1
        elif m == new:
            counts["new"] += 1
            # Killed between the state's two renames: the new map still waits in "<path>.new".
            if "state.map.new" in left:
                counts["between"] += 1
        else:
            counts["broken"] += 1
            details.append("%s: state %d, expected old %d or new %d" % (snap, m, old, new))
    saves = sum(s[3] for s in snapshots)
    return counts, max_leftovers, saves, details


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--kills", type=int, default=100, help="kills per kind (default 100)")
    ap.add_argument("--build", default=os.path.join(here, "..", "build", "core"),
                    help="CMake build folder holding test/save_kill_driver")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--max-delay-s", type=float, default=0.3,
                    help="kill at a uniform instant in [0, T] after the driver is ready")
    ap.add_argument("--kinds", default="map,haptic,state")
    args = ap.parse_args()
    driver = os.path.join(args.build, "test", "save_kill_driver")
    if not os.access(driver, os.X_OK):
        sys.exit("no driver at %s: cmake --build %s --target save_kill_driver" %
                 (driver, args.build))
    rng = random.Random(args.seed)
    failed = False
    work = tempfile.mkdtemp(prefix="kill_loop_")
    try:
        for kind in args.kinds.split(","):
            counts, leftovers, saves, details = run_kind(driver, kind, args.kills, rng,
                                                         args.max_delay_s, work)
            between = (" (%d of them killed between the two renames)" % counts["between"]
                       if kind == "state" else "")
            print("%-6s kills %4d  old %4d  new %4d%s  mixed %d  broken %d  "
                  "(completed saves between kills: %d; most leftover files after a kill: %d)" %
                  (kind, args.kills, counts["old"], counts["new"], between, counts["mixed"],
                   counts["broken"], saves, leftovers))
            for d in details[:10]:
                print("  " + d)
            # One save's temporary files at most (the map part and one .partial for a state).
            if counts["mixed"] or counts["broken"] or leftovers > 2:
                failed = True
            sys.stdout.flush()
    finally:
        shutil.rmtree(work, ignore_errors=True)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
