#!/usr/bin/env python3
"""isph's dam-break-bench beside SPlisHSPlasH's DFSPH, run alternately on one machine.

Both codes simulate the same 2D dam break for one second: a 1 m x 2 m water column at the
left of a 4 m x 3 m tank, spacing 0.01 m (20,000 fluid particles). isph runs
`isph bench dam-break-bench --time 0`; DFSPH runs dam-break-dfsph.json (volume-map walls,
CFL factor 1, 0.1 % density and divergence error) with `--no-gui --no-initial-pause`.
The runs alternate (isph, DFSPH, isph, DFSPH, ...) so that a drift of the machine's speed
falls on both codes alike, and both get the same number of OpenMP threads.

isph's time is its whole run (set-up included). DFSPH's is given twice: its step loop
(the sum of its "SimStep" timer, which leaves out the scene's set-up and the volume map)
and the whole process. The ratio printed is isph's time over DFSPH's step loop, the
comparison most favourable to DFSPH.

The peer is neither vendored nor built here: pass the path of an SPHSimulator binary
built from https://github.com/InteractiveComputerGraphics/SPlisHSPlasH. Without one only
isph runs. See README.md beside this file.
"""
from __future__ import annotations

import argparse
import os
import re
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent


def run(cmd: list[str], env: dict[str, str], log: Path) -> tuple[float, str]:
    """Run cmd, return (wall seconds, stdout + stderr); stop the script if it fails."""
    start = time.monotonic()
    proc = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wall = time.monotonic() - start
    log.write_text(proc.stdout)
    if proc.returncode != 0:
        sys.exit(f"error: {' '.join(cmd)} exited with {proc.returncode}; its output is in {log}")
    return wall, proc.stdout


def isph_figures(text: str, log: Path) -> dict[str, float]:
    """The run's wall time, steps and mean solver iterations from `isph bench`'s report."""
    wall = re.search(r"^wall time ([0-9.eE+-]+) s", text, re.M)
    steps = re.search(r"(\d+) steps to t = ", text)
    iters = re.search(r"solver iterations per step: mean ([0-9.eE+-]+)", text)
    fluid = re.search(r"\((\d+) fluid", text)
    if not (wall and steps and iters and fluid):
        sys.exit(f"error: could not read isph's report in {log}")
    return {"wall": float(wall.group(1)), "steps": int(steps.group(1)),
            "iterations": float(iters.group(1)), "fluid": int(fluid.group(1))}


def dfsph_figures(text: str, log: Path) -> dict[str, float]:
    """DFSPH's step-loop time and step count from its timers ("Time sum" / "Average time")."""
    total = re.search(r"Time sum: SimStep: ([0-9.eE+-]+) ms", text)
    mean = re.search(r"Average time: SimStep: ([0-9.eE+-]+) ms", text)
    if not (total and mean):
        sys.exit(f"error: no SimStep timer in DFSPH's output ({log}); was the scene run to its end?")
    loop = float(total.group(1)) / 1000.0
    return {"loop": loop, "steps": round(float(total.group(1)) / float(mean.group(1)))}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--isph", default="build/isph", help="the isph binary (default build/isph)")
    parser.add_argument("--sph-simulator", help="SPlisHSPlasH's SPHSimulator binary (optional)")
    parser.add_argument("--repeats", type=int, default=2, help="runs of each code (default 2)")
    parser.add_argument("--threads", type=int, default=2, help="OpenMP threads for both (default 2)")
    parser.add_argument("--out", default="out/peers", help="folder for the logs (default out/peers)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="a setting passed to isph (repeatable)")
    args = parser.parse_args()

    isph = shutil.which(args.isph) or args.isph
    if not Path(isph).is_file():
        sys.exit(f"error: --isph {args.isph}: no such file")
    peer = None
    if args.sph_simulator:
        peer = shutil.which(args.sph_simulator) or args.sph_simulator
        if not Path(peer).is_file():
            sys.exit(f"error: --sph-simulator {args.sph_simulator}: no such file")
    if args.repeats < 1 or args.threads < 1:
        sys.exit("error: --repeats and --threads must be at least 1")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ, OMP_NUM_THREADS=str(args.threads))

    isph_cmd = [isph, "bench", "dam-break-bench", "--time", "0", "--threads", str(args.threads)]
    for s in args.set:
        isph_cmd += ["--set", s]
    rows_isph: list[dict[str, float]] = []
    rows_peer: list[dict[str, float]] = []
    for r in range(1, args.repeats + 1):
        log = out / f"isph-{r}.log"
        _, text = run(isph_cmd, env, log)
        rows_isph.append(isph_figures(text, log))
        print(f"isph run {r}: {rows_isph[-1]['wall']:.2f} s, {rows_isph[-1]['steps']} steps", flush=True)
        if peer:
            log = out / f"dfsph-{r}.log"
            peer_out = out / f"dfsph-{r}"
            cmd = [peer, "--no-gui", "--no-initial-pause", "--no-cache", "--stopAt", "1",
                   "--output-dir", str(peer_out), str(HERE / "dam-break-dfsph.json")]
            whole, text = run(cmd, env, log)
            rows_peer.append(dict(dfsph_figures(text, log), whole=whole))
            print(f"DFSPH run {r}: step loop {rows_peer[-1]['loop']:.2f} s, whole {whole:.2f} s, "
                  f"{rows_peer[-1]['steps']} steps", flush=True)

    print()
    print("| run | isph wall [s] | isph steps | isph mean iterations | DFSPH step loop [s] | DFSPH whole [s] | DFSPH steps |")
    print("|---|---|---|---|---|---|---|")
    for r in range(args.repeats):
        a = rows_isph[r]
        b = rows_peer[r] if peer else None
        peer_cols = f"{b['loop']:.2f} | {b['whole']:.2f} | {b['steps']}" if b else "– | – | –"
        print(f"| {r + 1} | {a['wall']:.2f} | {a['steps']} | {a['iterations']:.1f} | {peer_cols} |")
    if peer:
        wi = statistics.mean(a["wall"] for a in rows_isph)
        wd = statistics.mean(b["loop"] for b in rows_peer)
        si = statistics.mean(a["wall"] / a["steps"] for a in rows_isph)
        sd = statistics.mean(b["loop"] / b["steps"] for b in rows_peer)
        print()
        print(f"isph / DFSPH step loop: {wi / wd:.2f} (time), {si / sd:.2f} (per step), "
              f"{statistics.mean(a['steps'] for a in rows_isph) / statistics.mean(b['steps'] for b in rows_peer):.2f} (steps)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
