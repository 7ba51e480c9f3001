#!/usr/bin/python3
"""Plots of a mesotile-bench JSON file (docs/PERFORMANCE.md): PNGs into a folder.

usage: scripts/plot-bench.py BENCH.json OUT_DIR

Needs Debian's python3-matplotlib (a documentation tool, not a build or test dependency).
"""
import json
import os
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit("plot-bench.py: needs matplotlib (apt-get install python3-matplotlib, run with /usr/bin/python3)")


def bake_growth(data, out):
    groups = {}
    for row in data.get("bake_growth", []):
        name, value = row["case"].split("=")
        groups.setdefault(name, []).append((int(value), row["seconds"]))
    if not groups:
        return
    fig, axes = plt.subplots(1, len(groups), figsize=(3.2 * len(groups), 3.0))
    for ax, (name, points) in zip(axes, groups.items()):
        points.sort()
        ax.plot([p[0] for p in points], [p[1] for p in points], "o-")
        ax.set_xlabel(name.replace("_", " "))
        ax.set_ylabel("bake seconds (2 threads)")
        ax.set_xscale("log", base=2)
        ax.grid(alpha=0.3)
    fig.suptitle("Bake time of the default table with one count changed (bricks)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "bake-growth.png"), dpi=90)


def render_modes(data, out):
    rows = [r for r in data.get("render", []) if r["width"] == 1280]
    if not rows:
        return
    modes = list(dict.fromkeys(r["mode"] for r in rows))
    states = sorted({r.get("shadows", True) for r in rows}, reverse=True)
    fig, ax = plt.subplots(figsize=(7.5, 3.4))
    width = 0.8 / len(states)
    for i, state in enumerate(states):
        picked = [next((r for r in rows if r["mode"] == m and r.get("shadows", True) == state), None) for m in modes]
        values = [r["wall_ms"] if r else 0 for r in picked]
        err = [[r["wall_ms"] - r.get("wall_ms_min", r["wall_ms"]) if r else 0 for r in picked],
               [r.get("wall_ms_max", r["wall_ms"]) - r["wall_ms"] if r else 0 for r in picked]]
        ax.bar([j + i * width for j in range(len(modes))], values, width, yerr=err, capsize=2, label="shadow pass " + ("on" if state else "off"))
    ax.set_xticks([j + width * (len(states) - 1) / 2 for j in range(len(modes))], modes, rotation=20, fontsize=8)
    ax.set_ylabel("wall ms per frame")
    ax.set_title("Frame time per mode, default scene at 1280x720 (" + data.get("renderer", "") + ")", fontsize=9)
    ax.legend()
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "render-modes.png"), dpi=90)


def render_sizes(data, out):
    rows = data.get("render", [])
    states = sorted({r.get("shadows", True) for r in rows}, reverse=True)
    if not rows or len({r["width"] for r in rows}) < 2:
        return
    fig, axes = plt.subplots(1, len(states), figsize=(5.0 * len(states), 3.4), squeeze=False)
    for ax, state in zip(axes[0], states):
        for mode in dict.fromkeys(r["mode"] for r in rows):
            points = sorted((r["width"] * r["height"] / 1e6, r["wall_ms"]) for r in rows if r["mode"] == mode and r.get("shadows", True) == state)
            ax.plot([p[0] for p in points], [p[1] for p in points], "o-", label=mode)
        ax.set_xlabel("megapixels")
        ax.set_ylabel("wall ms per frame")
        ax.set_title("shadow pass " + ("on" if state else "off"))
        ax.grid(alpha=0.3)
    axes[0][-1].legend(fontsize=7)
    fig.suptitle("Frame time against screen size (320x180, 640x360, 1280x720)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "render-sizes.png"), dpi=90)


def compression(data, out):
    rows = data.get("memory", [])
    if not rows:
        return
    fig, ax = plt.subplots(figsize=(6.0, 3.6))
    for table in dict.fromkeys(r["table"] for r in rows):
        for weighting in ("none", "cos"):
            for bits in sorted({r.get("weight_bits", 16) for r in rows}, reverse=True):
                # Everything the GPU holds (W with theta_max, E, mips) when the bench counted it; older files: W + E only.
                points = sorted((r.get("gpu_ratio", r["raw_bytes"] / r["compressed_bytes"]), 100 * r["rms_fraction"], r["rank"])
                                for r in rows if r["table"] == table and r["weighting"] == weighting and r.get("weight_bits", 16) == bits)
                if points:
                    ax.plot([p[0] for p in points], [p[1] for p in points], "o-", label=f"{table}, weighting {weighting}, W {bits} bits")
    ax.axvline(8, color="gray", ls="--", lw=0.8)
    ax.axhline(1, color="gray", ls="--", lw=0.8)
    ax.text(8.2, 1.1, "target: >= 8x, <= 1%", fontsize=7, color="gray")
    ax.set_xlabel("compression ratio (raw GPU atlas / everything the compressed form uploads)")
    ax.set_ylabel("d RMS error, % of depth")
    ax.set_yscale("log")
    ax.set_title("SVD compression of the bricks table: error against size", fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "compression.png"), dpi=90)


def errorbar(ax, points, label=None):
    """points: (x, median, min, max), sorted by x."""
    ax.errorbar([p[0] for p in points], [p[1] for p in points],
                yerr=[[p[1] - p[2] for p in points], [p[3] - p[1] for p in points]], fmt="o-", capsize=2, label=label)


def render_ratios(data, out):
    rows = data.get("render_ratios", [])
    if not rows:
        return
    names = list(rows[0]["ratios"].keys())
    fig, ax = plt.subplots(figsize=(7.5, 3.4))
    width = 0.8 / len(rows)
    for i, row in enumerate(rows):
        med = [row["ratios"][n]["median"] for n in names]
        lo = [m - row["ratios"][n]["min"] for m, n in zip(med, names)]
        hi = [row["ratios"][n]["max"] - m for m, n in zip(med, names)]
        label = f'{row["width"]}x{row["height"]}, shadow pass ' + ("on" if row["shadows"] else "off")
        ax.bar([j + i * width for j in range(len(names))], med, width, yerr=[lo, hi], capsize=2, label=label)
    ax.set_xticks([j + width * (len(rows) - 1) / 2 for j in range(len(names))], names, fontsize=8)
    ax.set_ylabel("ratio of wall times within a round")
    ax.set_title("Mode ratios: median and range over interleaved rounds (" + data.get("renderer", "") + ")", fontsize=9)
    ax.legend(fontsize=6)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "render-ratios.png"), dpi=90)


def tiling(data, out):
    rows = [r for r in data.get("tiling", []) if not r.get("skipped")]
    if not rows:
        return
    fig, ax = plt.subplots(figsize=(6.0, 3.6))
    for mesh in dict.fromkeys(r["mesh"] for r in rows):
        points = sorted((r["triangles"], r["seconds_median"], r["seconds_min"], r["seconds_max"]) for r in rows if r["mesh"] == mesh)
        errorbar(ax, points, mesh)
    ax.axhline(2, color="gray", ls="--", lw=0.8)
    ax.axvline(1e5, color="gray", ls="--", lw=0.8)
    ax.text(1.05e5, 2.2, "target: <= 2 s at 100k", fontsize=7, color="gray")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("triangles")
    ax.set_ylabel("tiling::parametrize seconds (median, min-max)")
    ax.set_title("Engine tile coordinates against mesh size", fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "tiling.png"), dpi=90)


def reference_build(data, out):
    ref = data.get("reference_build")
    if not ref:
        return
    rows = ref["levels"]
    fig, ax = plt.subplots(figsize=(5.0, 3.4))
    errorbar(ax, [(r["triangles"], r["seconds_median"], r["seconds_min"], r["seconds_max"]) for r in rows])
    for r in rows:
        ax.annotate(f'level {r["level"]}', (r["triangles"], r["seconds_median"]), fontsize=7, xytext=(4, -8), textcoords="offset points")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("reference triangles")
    ax.set_ylabel("displaced_reference seconds")
    ax.set_title(f'Reference mesh build ({ref["object"]}, automatic level {ref["auto_level"]})', fontsize=9)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "reference-build.png"), dpi=90)


def refine_steps(data, out):
    rows = data.get("refine_steps")
    if not rows:
        return
    fig, ax = plt.subplots(figsize=(5.0, 3.4))
    for state in sorted({r["shadows"] for r in rows}, reverse=True):
        points = sorted((r["refine_steps"], r["wall_ms"], r["wall_ms_min"], r["wall_ms_max"]) for r in rows if r["shadows"] == state)
        errorbar(ax, points, "shadow pass " + ("on" if state else "off"))
    ax.set_xlabel("features.refine_steps")
    ax.set_ylabel("vdm wall ms per frame, 1280x720")
    ax.set_title("Cost of VDM refinement steps (median, range over rounds)", fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "refine-steps.png"), dpi=90)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__.strip().splitlines()[2])
    with open(sys.argv[1]) as f:
        data = json.load(f)
    os.makedirs(sys.argv[2], exist_ok=True)
    for plot in (bake_growth, render_modes, render_sizes, compression, render_ratios, tiling, reference_build, refine_steps):
        plot(data, sys.argv[2])


if __name__ == "__main__":
    main()
