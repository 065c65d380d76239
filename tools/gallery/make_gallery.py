#!/usr/bin/python3
# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""Render the README's gallery: every cloud type, a cumulus close-up, a
cumulus field from the ground and a contact sheet of an animation.

    /usr/bin/python3 tools/gallery/make_gallery.py [BUILD_DIR] [OUT_DIR]

BUILD_DIR defaults to build/, OUT_DIR to docs/images/.  The scenes are
written next to the pictures' folder in OUT_DIR/gallery-scenes/ so that
each picture can be remade by hand with gardner-composite.
"""

import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
BUILD = os.path.abspath(sys.argv[1] if len(sys.argv) > 1
                        else os.path.join(SOURCE, "build"))
OUT = os.path.abspath(sys.argv[2] if len(sys.argv) > 2
                      else os.path.join(SOURCE, "docs", "images"))
COMPOSITE = os.path.join(BUILD, "tools", "gardner-composite",
                         "gardner-composite")
SCENES = os.path.join(OUT, "gallery-scenes")

SUN = {"azimuth": 215, "elevation": 35, "color": [1.0, 0.97, 0.92],
       "intensity": 1.15}
SKY = {"gradient": {"zenith": [0.035, 0.1, 0.36],
                    "horizon": [0.42, 0.55, 0.76], "exponent": 0.55}}


def scene(camera, *layers):
    return {"camera": camera, "sun": SUN, "background": SKY,
            "layers": list(layers)}


def ground(pitch, vfov=60, res=(480, 270), heading=0):
    return {"position": [0, 0, 2], "heading": heading, "pitch": pitch,
            "vfov": vfov, "resolution": list(res)}


def render(name, sc, *extra):
    path = os.path.join(SCENES, name + ".json")
    with open(path, "w") as f:
        json.dump(sc, f, indent=1)
    out = os.path.join(OUT, name + ".png")
    cmd = [COMPOSITE, path, "-q"] + list(extra)
    if "--frames" not in extra:
        cmd += ["-o", out]
    print(" ".join(cmd))
    subprocess.run(cmd, check=True)
    return out


def main():
    os.makedirs(SCENES, exist_ok=True)
    # Every cloud type as the scene layer it makes by default.
    render("preset_cirrus", scene(ground(30), {"name": "c", "preset": "cirrus"}))
    render("preset_cirrostratus",
           scene(ground(30), {"name": "c", "preset": "cirrostratus"}))
    render("preset_altostratus",
           scene(ground(22), {"name": "c", "preset": "altostratus"}))
    render("preset_stratus", scene(ground(12), {"name": "c", "preset": "stratus"}))
    render("preset_stratocumulus",
           scene(ground(18), {"name": "c", "preset": "stratocumulus"}))
    render("preset_cumulus",
           scene(ground(24, vfov=45), {"name": "c", "preset": "cumulus",
                                       "position": [0, 4500], "seed": 3}))
    render("preset_cumulonimbus",
           scene(ground(17, vfov=50), {"name": "c", "preset": "cumulonimbus",
                                       "position": [0, 24000], "seed": 5}))
    # A cumulus close-up and a field from the ground.
    render("cluster_closeup",
           scene(ground(25, vfov=42, res=(640, 360)),
                 {"name": "cu", "preset": "cumulus", "position": [0, 3800],
                  "footprint": 1800, "height": 1200, "count": 24,
                  "seed": 11}))
    render("field_ground",
           scene(ground(9, vfov=55, res=(960, 360)),
                 {"name": "ci", "preset": "cirrus"},
                 {"name": "cuf", "type": "field", "preset": "cumulus",
                  "region": [-25000, 2500, 25000, 45000], "cover": 0.18,
                  "seed": 21}))
    # A contact sheet: 12 frames, 2 s apart, of clouds drifting and evolving
    # (frames 0, 6, ..., 66 at 3 frames per second).
    anim = scene(ground(20, vfov=55, res=(240, 135)),
                 {"name": "ci", "preset": "cirrus", "wind": [-120, 40, 0],
                  "evolve": 0.05},
                 {"name": "cu", "preset": "cumulus", "position": [-1800, 4500],
                  "seed": 7, "wind": [150, 0, 0], "evolve": 0.05})
    frames = os.path.join(OUT, "gallery-frames")
    os.makedirs(frames, exist_ok=True)
    render("animation", anim, "--frames", "0-66x6", "--fps", "3", "-o",
           os.path.join(frames, "anim.#.png"))
    names = [os.path.join(frames, "anim.%04d.png" % f) for f in range(0, 67, 6)]
    sheet = os.path.join(OUT, "animation_sheet.png")
    subprocess.run(["oiiotool"] + names
                   + ["--mosaic:pad=4", "4x3", "-o", sheet], check=True)
    for n in names:
        os.remove(n)
    os.rmdir(frames)
    print("wrote", OUT)


if __name__ == "__main__":
    main()
