#!/usr/bin/python3
"""Draws docs/architecture.svg: the stages of one time step with the data they read and
write, and the libraries with what each links.

    python3 tools/architecture_diagram.py [--out docs/architecture.svg] [--png FILE]

Needs matplotlib (Debian: python3-matplotlib). The picture is a drawing of
docs/architecture.md; edit both together.
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch  # noqa: E402

STAGE = "#dbe9f6"
DATA = "#fff2cc"
LIB = "#e2f0d9"
EXT = "#eeeeee"
HOOK = "#b03a2e"


def box(ax, x, y, w, h, title, body="", colour=STAGE, title_size=9.5, body_size=7.5, hook=""):
    """A rounded box with a bold title, a body and, in red, where new code goes."""
    ax.add_patch(FancyBboxPatch((x, y), w, h, boxstyle="round,pad=0.02,rounding_size=0.08",
                                fc=colour, ec="#444444", lw=0.9))
    if body:
        ax.text(x + w / 2, y + h - 0.12, title, ha="center", va="top", fontsize=title_size, weight="bold")
        ax.text(x + w / 2, y + h - 0.42, body, ha="center", va="top", fontsize=body_size, linespacing=1.25)
    else:
        ax.text(x + w / 2, y + h / 2, title, ha="center", va="center", fontsize=title_size, weight="bold")
    if hook:
        ax.text(x + w / 2, y + 0.08, hook, ha="center", va="bottom", fontsize=7.2, color=HOOK, style="italic",
                linespacing=1.15)


def arrow(ax, a, b, colour="#444444", style="-|>", lw=1.0, ls="-", rad=0.0):
    ax.add_patch(FancyArrowPatch(a, b, arrowstyle=style, mutation_scale=10, color=colour, lw=lw,
                                 linestyle=ls, connectionstyle=f"arc3,rad={rad}"))


def draw(out: pathlib.Path, png=None):
    fig, ax = plt.subplots(figsize=(13.0, 9.0))
    ax.set_xlim(0, 13.0)
    ax.set_ylim(0, 9.0)
    ax.axis("off")

    # ---- The run loop around a step ----
    ax.text(0.15, 8.9, "One time step and its data", fontsize=11.5, weight="bold", va="top")
    box(ax, 0.15, 7.75, 12.7, 0.7, "run_case (src/run/runner.cpp), every step:",
        "dt = time_step_limits() (Eq. 14, the viscous limit)  ->  Simulation<D>::advance(dt)  ->  "
        "at frame times: VTK, checkpoint, diagnostics row", colour=EXT, body_size=8)

    # ---- The stages of advance(), left to right ----
    stages = [
        ("1 walls", "WallModel::move:\neach body's motion\nlaw at t + dt", ""),
        ("2 neighbours", "NeighbourSearch:\nrenumbering, cells,\nVerlet list, pair\ncache, density (Eq. 8)", ""),
        ("3 free surface", "density threshold\n(section 5.2)\n(kinematics.hpp)", ""),
        ("4 prediction", "body force, frame\n(forces.hpp);\nViscousTerm: Morris,\nMonaghan, implicit",
         "new viscosity model:\na ViscousTerm kind"),
        ("5 pressure", "PressureProjection:\nnumber, assemble\n(Eq. 5, 11, 13),\nsolve (linalg), scatter", ""),
        ("6 correction", "v = v* - dt grad p / rho\n(Eq. 6, 10)", ""),
        ("7 advection", "positions (Eq. 7);\nshifting;\nwall safeguard;\nthen: divergence\ncheck", ""),
    ]
    w, h, gap, x0, y0 = 1.6, 1.95, 0.25, 0.15, 5.45
    centres = []
    for k, (title, body, hk) in enumerate(stages):
        x = x0 + k * (w + gap)
        box(ax, x, y0, w, h, title, body, hook=hk)
        centres.append((x + w / 2, y0))
        if k:
            arrow(ax, (x - gap, y0 + h / 2), (x, y0 + h / 2))
    arrow(ax, (6.5, 7.75), (6.5, y0 + h), colour="#444444")
    ax.text(6.6, 7.5, "advance(dt): each stage timed here", fontsize=7.5, style="italic", va="center")

    # ---- The data every stage reads and writes ----
    dy = 3.5
    box(ax, 0.4, dy, 5.9, 1.3, "Particles<D>  (include/isph/particles/)",
        "x, v, x0, m, rho, p, kind, body, mirror, free_surface, id, n\n"
        "each array named once in for_each_field (fields.hpp):\n"
        "renumbering loops over that list (permute_fields)",
        colour=DATA, hook="new per-particle field: one line in for_each_field (roles: output, state)")
    box(ax, 6.7, dy, 5.9, 1.3, "StepFields<D> and the stages' own arrays",
        "is_fluid, v_old, v_star, acc, rho_op (step_fields.hpp)\n"
        "PairCache<D>, NeighborList: the step's pairs\n"
        "(operators/pairs.hpp, neighbors/)", colour=DATA)
    for cx, cy in centres:
        target = (3.35, dy + 1.3) if cx < 6.5 else (9.65, dy + 1.3)
        arrow(ax, (cx, cy), target, colour="#888888", style="<|-|>", lw=0.6, ls=(0, (3, 2)))
    ax.text(6.5, dy + 1.55, "read / write", ha="center", fontsize=7.5, color="#666666")

    # ---- The libraries (src/CMakeLists.txt) ----
    ax.text(0.15, 3.12, "Libraries (src/CMakeLists.txt): each links only those below it", fontsize=11.5,
            weight="bold", va="top")
    ly = 0.1
    box(ax, 0.15, ly, 12.7, 0.7, "core: particles, kernels, neighbors, operators, boundary, linalg, scheme",
        "Eigen, OpenMP; hypre and MPI private to linalg; no Cairo, no giflib", colour=LIB)
    box(ax, 0.15, ly + 0.85, 2.9, 0.95, "geometry", "scenes, wall chains, fills", colour=LIB)
    box(ax, 3.2, ly + 0.85, 5.2, 0.95, "io", "case files, settings, built-in cases, checkpoints, VTK",
        colour=LIB, hook="new geometry: src/case/geometries/NAME.cpp + its line in registry.cpp")
    box(ax, 8.55, ly + 0.85, 4.3, 0.95, "render", "pictures, animations (Cairo, giflib)", colour=LIB)
    box(ax, 3.2, ly + 1.95, 2.55, 0.7, "run", "a case to its end", colour=LIB)
    box(ax, 5.9, ly + 1.95, 2.5, 0.7, "studies", "validate, reproduce", colour=LIB)
    box(ax, 8.55, ly + 1.95, 2.05, 0.7, "CLI", "apps/isph/cmd_*.cpp", colour=EXT)
    box(ax, 10.75, ly + 1.95, 2.1, 0.7, "your project", "find_package(isph)", colour=EXT)

    # Text stays text in the SVG (searchable, small); no date, so a rerun rewrites the same file.
    plt.rcParams["svg.fonttype"] = "none"
    plt.rcParams["svg.hashsalt"] = "isph"
    fig.savefig(out, bbox_inches="tight", metadata={"Date": None})
    if png:
        fig.savefig(png, dpi=110, bbox_inches="tight")
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="docs/architecture.svg", type=pathlib.Path)
    parser.add_argument("--png", type=pathlib.Path, help="also a PNG, to look at")
    args = parser.parse_args()
    draw(args.out, args.png)


if __name__ == "__main__":
    main()
