#!/usr/bin/python3
"""Cost per step of `isph bench dam-break-bench` against the particle count.

  tools/scaling.py run  --isph build/isph --csv docs/results/scaling/scaling.csv --particles 10000 100000 --steps 10 \
                        --config jacobi amg
  tools/scaling.py plot --csv docs/results/scaling/scaling.csv --png docs/results/scaling/scaling.png

`run` appends one row per (particle count, solver configuration) to the CSV, parsed from
the bench's report; `plot` draws the cost per step and the solver iterations per step
against the fluid particle count (Debian's python3-matplotlib). The cost per step is the
sum of the stage times over the steps (the set-up of the simulation is not in it), in wall
time (step_s) and in CPU time (step_cpu_s, the bench's "CPU time of the steps"); cpu_s
is the CPU time (user + system) of the whole process, set-up included, from
/usr/bin/time, and load1 the machine's one-minute load average when the run started (the
machine may be shared).
"""
import argparse
import csv
import os
import re
import subprocess
import sys

CONFIGS = {
    # The paper's solver, the case default.
    "jacobi": [],
    "cg-jacobi": ["pressure.solver=cg"],
    # With a free surface the pressure matrix is symmetric positive definite: CG applies.
    "amg": ["pressure.solver=cg", "pressure.preconditioner=amg"],
    # The same with a multigrid set-up at every step (the default keeps one for up to
    # pressure.amg_setup_interval = 10 steps).
    "amg-every": ["pressure.solver=cg", "pressure.preconditioner=amg", "pressure.amg_setup_interval=1"],
    "bicgstab-amg": ["pressure.preconditioner=amg"],
}

FIELDS = ["config", "target", "particles", "fluid", "dx", "steps", "threads", "wall_s", "step_s", "step_cpu_s", "solve_s",
          "assembly_s", "neighbours_s", "mean_iterations", "max_iterations", "failed_solves", "peak_mb",
          "bytes_per_particle", "cpu_s", "load1"]


def parse(text):
    def grab(pattern, cast=float):
        m = re.search(pattern, text)
        if not m:
            raise ValueError(f"bench output lacks /{pattern}/:\n{text}")
        return cast(m.group(1))

    row = {
        "particles": grab(r"(\d+) particles \(", int),
        "fluid": grab(r"\((\d+) fluid", int),
        "dx": grab(r"dx = ([0-9.eE+-]+) m"),
        "steps": grab(r"(\d+) steps to", int),
        "threads": grab(r"on (\d+) threads", int),
        "wall_s": grab(r"wall time ([0-9.eE+-]+) s"),
        "mean_iterations": grab(r"mean ([0-9.]+), max"),
        "max_iterations": grab(r"max (\d+); failed", int),
        "failed_solves": grab(r"failed solves (\d+)", int),
        "peak_mb": grab(r"peak memory ([0-9.]+) MB"),
        "bytes_per_particle": grab(r"MB \(([0-9.]+) bytes per particle"),
    }
    stages = {}
    for name in ("boundaries", "neighbours", "free surface", "prediction", "assembly", "solve", "correction",
                 "advection"):
        stages[name] = grab(r"\n\s*" + name + r"\s+([0-9.]+) s")
    steps = max(row["steps"], 1)
    row["step_s"] = sum(stages.values()) / steps
    row["step_cpu_s"] = grab(r"CPU time of the steps ([0-9.eE+-]+) s") / steps
    row["solve_s"] = stages["solve"] / steps
    row["assembly_s"] = stages["assembly"] / steps
    row["neighbours_s"] = stages["neighbours"] / steps
    return row


def run(args):
    new = not os.path.exists(args.csv)
    with open(args.csv, "a", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS)
        if new:
            w.writeheader()
        for n in args.particles:
            for config in args.config:
                cmd = [args.isph, "bench", args.case, "--particles", str(n), "--steps", str(args.steps),
                       "--threads", str(args.threads)]
                for s in CONFIGS[config]:
                    cmd += ["--set", s]
                print(" ".join(cmd), flush=True)
                load1 = os.getloadavg()[0]
                timing = args.csv + ".time"
                out = subprocess.run(["/usr/bin/time", "-f", "%U %S", "-o", timing] + cmd, check=True,
                                     capture_output=True, text=True).stdout
                row = parse(out)
                with open(timing) as t:
                    user, system = (float(v) for v in t.read().split()[-2:])
                os.remove(timing)
                row["cpu_s"] = round(user + system, 2)
                row["load1"] = round(load1, 2)
                row["config"] = config
                row["target"] = n
                print(f"  {row['fluid']} fluid: {row['step_s']:.3f} s per step, {row['mean_iterations']} iterations, "
                      f"{row['bytes_per_particle']} bytes per particle", flush=True)
                w.writerow(row)
                f.flush()


def plot(args):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = list(csv.DictReader(open(args.csv)))
    labels = {"jacobi": "BiCGSTAB + Jacobi (the paper's)", "cg-jacobi": "CG + Jacobi",
              "amg": "CG + AMG (BoomerAMG, set-up kept up to 10 steps)",
              "amg-every": "CG + AMG, a set-up every step", "bicgstab-amg": "BiCGSTAB + AMG"}
    # One thread: the CPU time of the steps (fair on a shared machine); more: wall time.
    threads = {int(r["threads"]) for r in rows}
    one = threads == {1}
    cost = "step_cpu_s" if one else "step_s"
    cost_label = "CPU time per step [s], one thread" if one else \
        f"wall time per step [s], {'/'.join(str(t) for t in sorted(threads))} threads"
    fig, (ax1, ax2, ax3) = plt.subplots(1, 3, figsize=(15, 4.5))
    for config in [c for c in CONFIGS if any(r["config"] == c for r in rows)]:
        rs = sorted((r for r in rows if r["config"] == config), key=lambda r: int(r["fluid"]))
        n = [int(r["fluid"]) for r in rs]
        ax1.loglog(n, [float(r[cost]) for r in rs], "o-", label=labels[config])
        ax2.semilogx(n, [float(r["mean_iterations"]) for r in rs], "o-", label=labels[config])
        ax3.semilogx(n, [float(r["bytes_per_particle"]) for r in rs], "o-", label=labels[config])
    all_n = sorted({int(r["fluid"]) for r in rows})
    if all_n:
        ref = [r for r in rows if r["config"] == "amg" and int(r["fluid"]) == all_n[0]] or rows[:1]
        t0 = float(ref[0][cost])
        ax1.loglog(all_n, [t0 * m / all_n[0] for m in all_n], "k:", label="proportional to N")
    ax1.set_xlabel("fluid particles N")
    ax1.set_ylabel(cost_label)
    ax1.set_title("dam-break-bench: cost per step")
    ax1.grid(True, which="both", alpha=0.3)
    ax1.legend(fontsize=8)
    ax2.set_xlabel("fluid particles N")
    ax2.set_ylabel("pressure solver iterations per step (mean)")
    ax2.set_title("iterations per step")
    ax2.grid(True, which="both", alpha=0.3)
    ax2.legend(fontsize=8)
    ax3.set_xlabel("fluid particles N")
    ax3.set_ylabel("peak resident memory / all particles [bytes]")
    ax3.set_title("memory per particle (the program included)")
    ax3.axhline(1000.0, color="k", ls=":", lw=1, label="1 KB")
    ax3.set_ylim(bottom=0)
    ax3.grid(True, which="both", alpha=0.3)
    ax3.legend(fontsize=8)
    fig.suptitle(args.title, fontsize=9)
    fig.tight_layout()
    fig.savefig(args.png, dpi=110)
    print(f"wrote {args.png}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="mode", required=True)
    r = sub.add_parser("run")
    r.add_argument("--isph", default="build/isph")
    r.add_argument("--case", default="dam-break-bench")
    r.add_argument("--csv", required=True)
    r.add_argument("--particles", type=int, nargs="+", required=True)
    r.add_argument("--steps", type=int, default=10)
    r.add_argument("--threads", type=int, default=1)
    r.add_argument("--config", nargs="+", choices=sorted(CONFIGS), default=["jacobi", "amg"])
    p = sub.add_parser("plot")
    p.add_argument("--csv", required=True)
    p.add_argument("--png", required=True)
    p.add_argument("--title", default="")
    args = ap.parse_args()
    return run(args) if args.mode == "run" else plot(args)


if __name__ == "__main__":
    sys.exit(main())
