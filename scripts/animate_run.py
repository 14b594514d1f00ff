#!/usr/bin/python3
"""An animation of one `wormtune simulate` run: the worm in its pipe, as a GIF.

Usage: /usr/bin/python3 scripts/animate_run.py RUN_DIR [--out FILE.gif] [--every S] [--width PX]

Reads RUN_DIR/series.csv and config.resolved.yaml (a run directory of simulate, reproduce,
fit-sine or a gait's replay/) and writes RUN_DIR/plots/animation.gif (or --out): a frame
every S simulated seconds (default 0.1 s, played at 10 frames a second, so in real time),
each segment drawn as its rhombus (its length and height from series.csv), coloured by its
contact state (grey stick, red impact, blue sliding backward, pink sliding forward, green
free), inside the pipe's wall drawn from its radius profile (config.resolved.yaml: the base
radius, its raised-cosine narrowings or its table). The vertical scale is exaggerated 3x.
Needs Debian's python3-pil.
"""
import argparse
import csv
import math
import pathlib
import sys

import yaml

from pipe_profile import radius_profile

try:
    from PIL import Image, ImageDraw
except ImportError:
    sys.exit("animate_run.py: needs PIL (Debian: apt-get install python3-pil)")

STATE_COLOURS = {0: (120, 200, 110), 1: (128, 128, 128), 2: (220, 30, 30), 3: (65, 105, 225), 4: (255, 105, 180)}
WALL = (70, 70, 70)
VERTICAL = 3.0  # exaggeration of the radial scale


def read_series(path, segments):
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        rows = []
        for row in reader:
            rows.append((float(row["t_s"]), [float(row[f"x{j}_m"]) for j in range(segments + 1)],
                         [float(row[f"l{i}_m"]) for i in range(1, segments + 1)],
                         [int(float(row[f"state{i}"])) for i in range(1, segments + 1)]))
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("run_dir", type=pathlib.Path)
    parser.add_argument("--out", type=pathlib.Path)
    parser.add_argument("--every", type=float, default=0.1, help="simulated seconds between frames")
    parser.add_argument("--width", type=int, default=800, help="the image's width in pixels")
    args = parser.parse_args()
    run = args.run_dir
    if not (run / "series.csv").is_file() or not (run / "config.resolved.yaml").is_file():
        sys.exit(f"animate_run.py: {run} has no series.csv and config.resolved.yaml (not a wormtune run)")
    config = yaml.safe_load((run / "config.resolved.yaml").read_text())
    n, l0 = config["body"]["segments"], config["body"]["link_length_m"]
    rows = read_series(run / "series.csv", n)
    if len(rows) < 2:
        sys.exit(f"animate_run.py: {run}/series.csv has fewer than two samples")
    radius = radius_profile(config["pipe"])
    length = config["pipe"]["length_m"]
    x_lo = min(0.0, min(min(x) for _, x, _, _ in rows)) - 0.02
    x_hi = max(length, max(max(x) for _, x, _, _ in rows)) + 0.02
    scale = args.width / (x_hi - x_lo)  # px per metre along the pipe
    r_max = max(config["pipe"]["radius_m"], l0)
    height = int(2 * r_max * scale * VERTICAL) + 40
    mid = (height - 20) / 2 + 20

    def px(x):
        return (x - x_lo) * scale

    def py(y):
        return mid - y * scale * VERTICAL

    wall_x = [x_lo + k * (x_hi - x_lo) / 400 for k in range(401)]
    background = Image.new("RGB", (args.width, height), "white")
    draw = ImageDraw.Draw(background)
    for sign in (1, -1):
        edge = [(px(x), py(sign * radius(x) if 0 <= x <= length else sign * r_max * 1.2)) for x in wall_x]
        outside = [(px(x_lo), py(sign * r_max * 1.3))] + edge + [(px(x_hi), py(sign * r_max * 1.3))]
        draw.polygon(outside, fill=(225, 225, 225))
        draw.line([(px(x), py(sign * radius(x))) for x in wall_x if 0 <= x <= length], fill=WALL, width=2)
    label = f"controller {config['controller']['type']}, {n} segments; vertical scale x{VERTICAL:g}"

    frames, next_t = [], rows[0][0]
    for t, x, lengths, states in rows:
        if t + 1e-9 < next_t:
            continue
        next_t = t + args.every
        frame = background.copy()
        d = ImageDraw.Draw(frame)
        for i in range(n):
            a, b = x[i], x[i + 1]
            half = math.sqrt(max(l0 * l0 - (lengths[i] / 2) ** 2, 0.0))  # half the rhombus' height
            c = (a + b) / 2
            d.polygon([(px(a), py(0)), (px(c), py(half)), (px(b), py(0)), (px(c), py(-half))],
                      fill=STATE_COLOURS.get(states[i], (0, 0, 0)), outline=(30, 30, 30))
        d.text((6, 4), f"t = {t:5.2f} s   {label}", fill=(0, 0, 0))
        frames.append(frame.convert("P", palette=Image.ADAPTIVE, colors=16))
    out = args.out or run / "plots" / "animation.gif"
    out.parent.mkdir(parents=True, exist_ok=True)
    frames[0].save(out, save_all=True, append_images=frames[1:], duration=int(round(args.every * 1000)), loop=0,
                   optimize=True)
    print(f"animation in {out}: {len(frames)} frames, {out.stat().st_size // 1024} kB")


if __name__ == "__main__":
    main()
