#!/usr/bin/python3
"""The plot of one `wormtune fit-sine` output directory.

Usage: /usr/bin/python3 scripts/plot_fit.py DIR

Reads DIR/fit.json and DIR/fit_trace.csv (the fitted segment's force, the fitted clipped
sine and the residual over the window, of the first seed) and writes DIR/fit.png: the first
few cycles of data and fit above, with the paper's clipped sine (fit.json's paper: A 70 N,
b 7.5 N, clip 50 N) drawn at the fit's frequency and phase for comparison of the shapes,
and the residuals over the whole window below.
"""
import csv
import json
import sys

import numpy as np

import plot_reproduce as figures

CYCLES = 4  # cycles drawn in the upper panel


def main():
    out = figures.directory_argument(__doc__)
    missing = [f for f in ("fit.json", "fit_trace.csv") if not (out / f).is_file()]
    if missing:
        sys.exit(f"plot_fit.py: {out} has no {', '.join(missing)} (not a wormtune fit-sine output)")
    fit = json.loads((out / "fit.json").read_text())
    with open(out / "fit_trace.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    t, F, model, residual = (np.array([float(r[k]) for r in rows]) for k in ("t_s", "F_N", "fit_N", "residual_N"))
    p = fit["fit"]
    shown = t <= t[0] + CYCLES / p["f_Hz"]["value"]
    clip = f"c = {p['c_N']['value']:.1f} N" if p["clip_active"] else "no clip"
    fig, (top, bottom) = figures.plt.subplots(2, 1, figsize=(9, 6), height_ratios=[2, 1])
    top.plot(t[shown], F[shown], ".", ms=2, color="0.4", label=f"segment {fit['segment']} force")
    top.plot(t[shown], model[shown], color="C3",
             label=f"fit: A = {p['A_N']['value']:.1f} N, b = {p['b_N']['value']:.1f} N, {clip}, "
                   f"f = {p['f_Hz']['value']:.3f} Hz")
    paper = fit.get("paper")
    if paper:  # the first trace's frequency and phase: the fit_trace.csv shown
        f0, phi0 = p["f_per_trace_Hz"][0]["value"], p["phi_rad"][0]["value"]
        ts = t[shown]
        top.plot(ts, np.minimum(paper["c_N"], paper["A_N"] * np.sin(2 * np.pi * f0 * ts + phi0) + paper["b_N"]),
                 color="C2", ls="--", lw=1,
                 label=f"the paper's: A = {paper['A_N']:g} N, b = {paper['b_N']:g} N, c = {paper['c_N']:g} N "
                       "(at the fit's f and phase)")
    seeds = fit.get("seeds") or []
    which = f"seed {seeds[0]['seed']}" + (f" (the first of {len(seeds)}; the fit pools them)" if len(seeds) > 1 else "") \
        if seeds else "the source run"
    top.set_ylabel("actuator force (N)")
    top.set_title(f"clipped-sine fit of segment {fit['segment']}, {which}: R² = {p['r2']:.3f}, "
                  f"RMSE = {p['rmse_N']:.2f} N", fontsize=10)
    top.legend(loc="lower right", fontsize=7)
    bottom.plot(t, residual, lw=0.6, color="C0")
    bottom.axhline(0, color="k", lw=0.5)
    bottom.set_xlabel("t (s)")
    bottom.set_ylabel("residual (N)")
    fig.tight_layout()
    fig.savefig(out / "fit.png", dpi=120)
    print(f"plot in {out}: fit.png")


if __name__ == "__main__":
    main()
