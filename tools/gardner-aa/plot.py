#!/usr/bin/python3
# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""Draw gardner-aa's pictures from its output folder.

    /usr/bin/python3 tools/gardner-aa/plot.py OUT [--prefix aa_] [--dest DIR]

Reads OUT/profile.csv, OUT/table.csv and OUT/sky_*.exr (written by `gardner-aa --out OUT`)
and writes, into DIR (default OUT):

  <prefix>error_vs_distance.png  RMSE against the reference per distance
                                 bin (skies, sweep skies, ellipsoids) or
                                 footprint (zoom), one line per render
  <prefix>horizon.png            the sky just above the horizon in every
                                 render, one strip each, top to bottom
  <prefix>readme.png             the same for the reference, none, box r2,
                                 the default box and ts aniso (the README's
                                 antialiasing picture)
  <prefix>table.md               table.csv as Markdown tables, one per
                                 setup and channel (for the README)

Needs Debian's python3-matplotlib, python3-numpy and python3-openimageio.
Files are written under a temporary name and renamed, so a failed run leaves
no partial picture.
"""

import argparse
import csv
import os
import sys
import warnings

try:
    import numpy as np
    import OpenImageIO as oiio
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as e:
    sys.exit("plot.py: %s; run with Debian's /usr/bin/python3 "
             "(python3-numpy, python3-matplotlib, python3-openimageio)" % e)

# Renders in the table's order, with a style per family: the model's modes
# (revision 3 by default) solid, revision 1's dashed, revision 2's box
# dash-dotted, the experiments on revision 2's box (ramp expectation,
# sidebands) dotted, the alternatives in grey and black.
STYLE = {
    "none": dict(color="#d62728", ls="-"),
    "truncate": dict(color="#ff7f0e", ls="-"),
    "fade": dict(color="#2ca02c", ls="-"),
    "box": dict(color="#1f77b4", ls="-"),
    "truncate r1": dict(color="#ff7f0e", ls="--"),
    "fade r1": dict(color="#2ca02c", ls="--"),
    "box r1": dict(color="#1f77b4", ls="--"),
    "box r2": dict(color="#17becf", ls="-."),
    "box+erf": dict(color="#9467bd", ls=":"),
    "box+sb": dict(color="#8c564b", ls=":"),
    "none 4x4": dict(color="black", ls="-"),
    "ts trilinear": dict(color="#7f7f7f", ls="-."),
    "ts aniso": dict(color="#7f7f7f", ls="-"),
}
SKY_BLUE = np.array([0.18, 0.32, 0.62], dtype=np.float32)


# gardner-aa's setups in its order; any other name after them.
SETUPS = ["sky", "sky_rotated", "zoom", "ellipsoids"] + [
    "sweep%d" % k for k in range(1, 7)]


def setup_order(name):
    return (SETUPS.index(name), name) if name in SETUPS else (len(SETUPS),
                                                               name)


def fail(why):
    sys.exit("plot.py: " + why)


def read_profile(path):
    """{(setup, channel): {mode: (x_mid, rmse)}} and each setup's quantity."""
    if not os.path.isfile(path):
        fail("%s is missing; run gardner-aa --out first" % path)
    out, quantity = {}, {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            key = (row["setup"], row["channel"])
            lo, hi = float(row["lo"]), float(row["hi"])
            xs, ys = out.setdefault(key, {}).setdefault(row["mode"], ([], []))
            xs.append((lo * hi) ** 0.5)
            ys.append(float(row["rmse"]))
            quantity[row["setup"]] = row["quantity"]
    return out, quantity


def read_exr(path):
    """{channel name: (H, W) float32}: channels by name (OpenEXR stores
    them sorted)."""
    buf = oiio.ImageBuf(path)
    if buf.has_error:
        fail("cannot read %s: %s" % (path, buf.geterror()))
    px = buf.get_pixels(oiio.FLOAT)
    if px is None:
        fail("cannot read %s: %s" % (path, buf.geterror()))
    names = buf.spec().channelnames
    return {n: px[:, :, k] for k, n in enumerate(names)}


def save(fig, path):
    tmp = os.path.join(os.path.dirname(path) or ".",
                       "." + os.path.basename(path) + ".tmp.png")
    try:
        fig.savefig(tmp, dpi=110)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    plt.close(fig)


def plot_profiles(profile, quantity, path):
    panels = [(s, c) for s, c in [("sky", "T"), ("sky", "TR"), ("sky", "S"),
                                  ("sky_rotated", "T"), ("sky_rotated", "TR"),
                                  ("zoom", "T"), ("ellipsoids", "T"),
                                  ("ellipsoids", "TR"), ("ellipsoids", "S")]
              if (s, c) in profile]
    # Every other setup (the sweep skies) by its T, in gardner-aa's order.
    panels += sorted({(s, c) for s, c in profile
                      if c == "T" and s not in SETUPS[:4]},
                     key=lambda sc: setup_order(sc[0]))
    if not panels:
        fail("profile.csv holds no rows")
    cols = 3 if len(panels) > 2 else len(panels)
    rows = (len(panels) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.6 * cols, 3.6 * rows),
                             squeeze=False)
    for ax in axes.flat[len(panels):]:
        ax.axis("off")
    for ax, (setup, ch) in zip(axes.flat, panels):
        modes = profile[(setup, ch)]
        for mode in STYLE:
            if mode not in modes:
                continue
            if ch == "T" and mode == "box+erf":  # T is box r2's
                continue  # the ramp changes TR and S only
            xs, ys = modes[mode]
            ax.plot(xs, ys, label=mode, lw=1.4, **STYLE[mode])
        ax.set_xscale("log")
        ax.set_yscale("log")
        q = quantity[setup]
        ax.set_xlabel("distance (world units)" if q == "distance"
                      else "footprint, base periods per pixel")
        ax.set_ylabel("RMSE of %s" % ch)
        ax.set_title("%s: %s" % (setup, ch))
        ax.grid(True, which="both", alpha=0.25)
    seen = {}
    for ax in axes.flat[:len(panels)]:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            seen.setdefault(lab, h)
    labels = [m for m in STYLE if m in seen]
    handles = [seen[m] for m in labels]
    fig.legend(handles, labels, loc="lower center", ncol=6, fontsize=8,
               frameon=False)
    fig.suptitle("1 sample per pixel against a %s reference" %
                 "stratified aa=none", fontsize=10)
    fig.tight_layout(rect=(0, 0.07, 1, 0.96))
    save(fig, path)


def display(img):
    """The shaded cloud over a blue sky, sRGB-ish for the screen."""
    s, tr = img["S"], img["TR"]
    rgb = s[:, :, None] + tr[:, :, None] * SKY_BLUE[None, None, :]
    return np.clip(rgb, 0, 1) ** (1 / 2.2)


def plot_horizon(out_dir, path, modes):
    ref = read_exr(os.path.join(out_dir, "sky_reference.exr"))
    measured = ref["measured"] > 0.5
    rows = np.nonzero(measured.any(axis=1))[0]
    if rows.size == 0:
        fail("sky_reference.exr measures no pixel")
    last = rows[-1]
    # From where the median footprint passes 1/8 base period (the far
    # band's start) down to the horizon.
    nu = np.where(measured, ref["nu"], np.nan)
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # rows under horizon
        med = np.nanmedian(nu, axis=1)
    far = np.nonzero(np.nan_to_num(med, nan=0) >= 0.125)[0]
    first = far[0] if far.size else max(0, last - 24)
    first = max(0, min(first, last - 8))
    strips = [("reference", ref)]
    for m in modes:
        f = os.path.join(out_dir, "sky_%s.exr" % m.replace(" ", "_")
                         .replace("+", "_"))
        if os.path.isfile(f):
            strips.append((m, read_exr(f)))
    # One composite image, pixels 1:1 (an integer enlargement, nearest),
    # strips separated by a gap, each labelled on the left.
    scale = max(1, int(round(900.0 / ref["T"].shape[1])))
    gap, label_w = 6, 120
    tiles = []
    for name, img in strips:
        crop = {k: v[first:last + 1] for k, v in img.items()}
        rgb = display(crop).repeat(scale, axis=0).repeat(scale, axis=1)
        tiles.append((name, rgb))
    h, w = tiles[0][1].shape[:2]
    total_h = len(tiles) * h + (len(tiles) - 1) * gap
    canvas = np.ones((total_h, w, 3), dtype=np.float32)
    for k, (_, rgb) in enumerate(tiles):
        canvas[k * (h + gap):k * (h + gap) + h] = rgb
    fig = plt.figure(figsize=((w + label_w) / 100.0, total_h / 100.0),
                     dpi=100)
    fig.figimage(canvas, xo=label_w, yo=0, origin="upper")
    for k, (name, _) in enumerate(tiles):
        y = 1 - (k * (h + gap) + h / 2.0) / total_h
        fig.text((label_w - 8) / float(w + label_w), y, name, ha="right",
                 va="center", fontsize=9)
    tmp = os.path.join(os.path.dirname(path) or ".",
                       "." + os.path.basename(path) + ".tmp.png")
    try:
        fig.savefig(tmp, dpi=100)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    plt.close(fig)


def fmt(v, spec="%.4f"):
    return "-" if v in ("", None) else spec % float(v)


def write_markdown(table_csv, path):
    """table.csv as Markdown: per setup and channel, one row per render."""
    with open(table_csv, newline="") as f:
        rows = list(csv.DictReader(f, restval=""))
    refs = {r["setup"]: r for r in rows if r["channel"] == "all"}
    lines = []
    setups = sorted({r["setup"] for r in rows}, key=setup_order)
    for setup in setups:
        for ch in ("T", "TR", "S"):
            sel = [r for r in rows if r["setup"] == setup
                   and r["channel"] == ch]
            if not sel:
                continue
            ref = refs.get(setup)
            lines.append("**%s, %s** (reference: %s spp, %s ns/pixel)\n"
                         % (setup, ch, ref["spp"] if ref else "?",
                            fmt(ref["ns_per_pixel"], "%.0f") if ref else "?"))
            lines.append("| render | spp | RMSE | max | near | middle | far "
                         "| horizon | alias | ns/px | flicker |")
            lines.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:"
                         "|---:|")
            for r in sel:
                lines.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s "
                             "| %s | %s |" % (
                                 r["mode"], r["spp"], fmt(r["rmse"]),
                                 fmt(r["max"], "%.3f"), fmt(r["rmse_near"]),
                                 fmt(r["rmse_middle"]), fmt(r["rmse_far"]),
                                 fmt(r["rmse_horizon"]), fmt(r["alias_rms"]),
                                 fmt(r["ns_per_pixel"], "%.0f"),
                                 fmt(r["flicker"])))
            lines.append("")
    tmp = os.path.join(os.path.dirname(path) or ".",
                       "." + os.path.basename(path) + ".tmp")
    with open(tmp, "w") as f:
        f.write("\n".join(lines))
    os.replace(tmp, path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", help="gardner-aa's --out folder")
    ap.add_argument("--prefix", default="aa_",
                    help="file name prefix (default aa_)")
    ap.add_argument("--dest", help="where to write (default: the out folder)")
    a = ap.parse_args()
    dest = a.dest or a.out
    if not os.path.isdir(dest):
        fail("%s is not a folder" % dest)
    profile, quantity = read_profile(os.path.join(a.out, "profile.csv"))
    plot_profiles(profile, quantity,
                  os.path.join(dest, a.prefix + "error_vs_distance.png"))
    written = [a.prefix + "error_vs_distance.png"]
    if os.path.isfile(os.path.join(a.out, "sky_reference.exr")):
        plot_horizon(a.out, os.path.join(dest, a.prefix + "horizon.png"),
                     ["none", "box r1", "truncate", "fade", "box r2",
                      "box+erf", "box+sb", "box", "none 4x4", "ts trilinear",
                      "ts aniso"])
        written.append(a.prefix + "horizon.png")
        plot_horizon(a.out, os.path.join(dest, a.prefix + "readme.png"),
                     ["none", "box r2", "box", "ts aniso"])
        written.append(a.prefix + "readme.png")
    table_csv = os.path.join(a.out, "table.csv")
    if os.path.isfile(table_csv):
        write_markdown(table_csv, os.path.join(dest, a.prefix + "table.md"))
        written.append(a.prefix + "table.md")
    print("plot.py: wrote %s in %s" % (", ".join(written), dest))


if __name__ == "__main__":
    main()
