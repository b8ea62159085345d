#!/usr/bin/python3
"""Draws the plots of an `isph validate` report: for every case folder DIR/NAME that holds
a plot.csv (written by the C++ side: panels and the CSV series in each), DIR/NAME/plot.png.
The verdicts are the C++ side's; this script only draws. Usage: plot_validation.py DIR"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_xy(path):
    xs, ys = [], []
    with open(path) as f:
        rows = csv.reader(f)
        next(rows)
        for r in rows:
            xs.append(float(r[0]))
            ys.append(float(r[1]))
    return xs, ys


def draw(case_dir):
    panels, series = [], []
    with open(os.path.join(case_dir, "plot.csv")) as f:
        rows = csv.reader(f)
        next(rows)
        for r in rows:
            if r[0] == "panel":
                panels.append({"title": r[2], "xlabel": r[3], "ylabel": r[4], "equal": r[5] == "1"})
            elif r[0] == "series":
                series.append({"file": r[2], "label": r[3], "style": r[4], "panel": int(r[5])})
    if not panels:
        return
    fig, axes = plt.subplots(1, len(panels), figsize=(5.5 * len(panels), 4.5), squeeze=False)
    for k, p in enumerate(panels):
        ax = axes[0][k]
        for s in series:
            if s["panel"] != k:
                continue
            x, y = read_xy(os.path.join(case_dir, s["file"]))
            if s["style"] == "points":
                ax.plot(x, y, ".", ms=2, label=s["label"], alpha=0.6)
            elif s["style"] == "markers":
                ax.plot(x, y, "o", ms=5, mfc="none", label=s["label"])
            else:
                ax.plot(x, y, "-", lw=1.5, label=s["label"])
        ax.set_title(p["title"])
        ax.set_xlabel(p["xlabel"])
        ax.set_ylabel(p["ylabel"])
        if p["equal"]:
            ax.set_aspect("equal")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(os.path.basename(os.path.normpath(case_dir)))
    fig.tight_layout()
    fig.savefig(os.path.join(case_dir, "plot.png"), dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    root = sys.argv[1]
    for name in sorted(os.listdir(root)):
        d = os.path.join(root, name)
        if os.path.isfile(os.path.join(d, "plot.csv")):
            draw(d)


if __name__ == "__main__":
    main()
