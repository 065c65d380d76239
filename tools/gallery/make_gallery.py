#!/usr/bin/python3
# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""Render the README's pictures but the antialiasing one (gardner-aa's
plot.py makes it, docs/aa.md): the default scene, the plug-in's sky, every
cloud type, a cumulus close-up, a cumulus field from the ground and from
the air (its shadows on the ground) and a contact sheet of an animation.

    /usr/bin/python3 tools/gallery/make_gallery.py [BUILD_DIR] [OUT_DIR]

BUILD_DIR defaults to build/, OUT_DIR to docs/images/.  The scenes are
written next to the pictures' folder in OUT_DIR/gallery_scenes/ so that
each picture can be remade by hand with gardner-composite.

Each picture is rendered into a scratch folder and replaces the one in
OUT_DIR only when its decoded pixels differ (PNG bytes change with the
encoder's metadata even when the pixels do not): remaking an unchanged
gallery leaves a clean tree.
"""

import json
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np
import OpenImageIO as oiio

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
BUILD = os.path.abspath(sys.argv[1] if len(sys.argv) > 1
                        else os.path.join(SOURCE, "build"))
OUT = os.path.abspath(sys.argv[2] if len(sys.argv) > 2
                      else os.path.join(SOURCE, "docs", "images"))
COMPOSITE = os.path.join(BUILD, "tools", "gardner-composite",
                         "gardner-composite")
SCENES = os.path.join(OUT, "gallery_scenes")
SCRATCH = None  # set by main(): a folder in OUT, removed at the end

# The sun to the right of the view and a little behind it (the cameras
# look north, +Y), low enough that each cloud has a lit and a shaded side.
SUN = {"azimuth": 110, "elevation": 30, "color": [1.0, 0.97, 0.92],
       "intensity": 1.15}
SKY = {"gradient": {"zenith": [0.035, 0.1, 0.36],
                    "horizon": [0.42, 0.55, 0.76], "exponent": 0.55}}
# Aerial perspective: the horizon's colour at 50 km's e-folding distance.
HAZE = {"visibility": 50000}
# The ground of the default scene: fields under the haze.
GROUND = {"name": "ground", "type": "ground", "terms": "auto",
          "fx": 0.0006, "fy": 0.0005, "seed": 12, "texture_rotation": 27,
          "ambient": 0.35, "texmix": 0.8, "specmix": 0.0,
          "color": [0.2, 0.25, 0.14]}
# Heaped clouds: self-shadowed, each ellipsoid's texture turned its own way.
HEAPED = {"shadow_density": 0.004, "texture_rotation": "random"}


def scene(camera, *layers):
    out = []
    for l in layers:
        l = dict(l)
        if l.get("type") in ("cluster", "field") or "position" in l:
            l = dict(HEAPED, **l)
        out.append(l)
    return {"camera": camera, "sun": SUN, "background": SKY, "haze": HAZE,
            "layers": [GROUND] + out}


def ground(pitch, vfov=60, res=(480, 270), heading=0):
    # 300 m up, as the default scene: the ground below the horizon lies
    # kilometres away, where the haze lays the horizon's colour over it.
    return {"position": [0, 0, 300], "heading": heading, "pitch": pitch,
            "vfov": vfov, "resolution": list(res)}


def pixels(path):
    """(spec's width, height, channels, format, float pixels) of an image,
    or None when it does not exist or cannot be read."""
    if not os.path.isfile(path):
        return None
    buf = oiio.ImageBuf(path)
    if buf.has_error:
        return None
    spec = buf.spec()
    return ((spec.width, spec.height, spec.nchannels, str(spec.format)),
            buf.get_pixels(oiio.FLOAT))


def install(made, dest):
    """Move `made` to `dest` unless `dest` already has the same pixels."""
    old, new = pixels(dest), pixels(made)
    if new is None:
        sys.exit("make_gallery.py: cannot read the picture just made, %s"
                 % made)
    if old is not None and old[0] == new[0] and np.array_equal(old[1],
                                                               new[1]):
        os.remove(made)
        print("unchanged", dest)
        return
    os.replace(made, dest)
    print("wrote", dest)


def write_if_changed(path, text):
    if os.path.isfile(path):
        with open(path) as f:
            if f.read() == text:
                return
    with open(path, "w") as f:
        f.write(text)


def render(name, sc, *extra):
    path = os.path.join(SCENES, name + ".json")
    write_if_changed(path, json.dumps(sc, indent=1))
    out = os.path.join(SCRATCH, name + ".png")
    cmd = [COMPOSITE, path, "-q"] + list(extra)
    if "--frames" not in extra:
        cmd += ["-o", out]
    print(" ".join(cmd))
    subprocess.run(cmd, check=True)
    if "--frames" not in extra:
        install(out, os.path.join(OUT, name + ".png"))


def main():
    global SCRATCH
    os.makedirs(SCENES, exist_ok=True)
    SCRATCH = tempfile.mkdtemp(prefix=".gallery-", dir=OUT)
    try:
        make()
    finally:
        shutil.rmtree(SCRATCH, ignore_errors=True)
    print("gallery in", OUT)


def make():
    # The README's first two pictures: the compositor's default scene, and
    # the plug-in's plane view as quickstart.sh's preview draws it (T as
    # colour, 1 - TR as opacity over blue), made at 2048x1024 and reduced.
    out = os.path.join(SCRATCH, "clouds.png")
    subprocess.run([COMPOSITE, "--default-scene", "-q", "-o", out],
                   check=True)
    install(out, os.path.join(OUT, "clouds.png"))
    sky, out = os.path.join(SCRATCH, "sky.exr"), os.path.join(SCRATCH,
                                                              "sky.png")
    env = dict(os.environ, OIIO_LIBRARY_PATH=os.path.join(BUILD, "plugins"))
    subprocess.run(["oiiotool", "gardner:res=2048x1024:seed=3", "-d", "float",
                    "-o", sky], check=True, env=env)
    subprocess.run(["oiiotool", sky, "--ch", "R=T,G=T,B=T", "--mulc", "0.45",
                    "--addc", "0.55", sky, "--ch", "R=TR,G=TR,B=TR",
                    "--invert", "--mul", sky, "--ch", "R=TR,G=TR,B=TR",
                    "--mulc", "0.22,0.42,0.78", "--add", "--resize", "640x320",
                    "-d", "uint8", "-o", out], check=True)
    install(out, os.path.join(OUT, "sky.png"))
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
           scene(ground(24, vfov=32), {"name": "c", "preset": "cumulus",
                                       "position": [0, 4500], "seed": 3}))
    render("preset_cumulonimbus",
           scene(ground(17, vfov=50), {"name": "c", "preset": "cumulonimbus",
                                       "position": [0, 24000], "seed": 5,
                                       "heading": 30}))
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
    # The field from the air, its shadows on the ground (model.md §10.11).
    render("cloud_shadows",
           scene({"position": [0, -6000, 5200], "heading": 0, "pitch": -32,
                  "vfov": 50, "resolution": [960, 540]},
                 {"name": "cuf", "type": "field", "preset": "cumulus",
                  "region": [-15000, -4000, 15000, 26000], "cover": 0.15,
                  "seed": 21}))
    # A contact sheet: 12 frames, 2 s apart, of clouds drifting and evolving
    # (frames 0, 6, ..., 66 at 3 frames per second).
    anim = scene(ground(20, vfov=55, res=(240, 135)),
                 {"name": "ci", "preset": "cirrus", "wind": [-120, 40, 0],
                  "evolve": 0.05},
                 {"name": "cu", "preset": "cumulus", "position": [-1800, 4500],
                  "seed": 7, "wind": [150, 0, 0], "evolve": 0.05})
    frames = os.path.join(SCRATCH, "gallery-frames")
    os.makedirs(frames, exist_ok=True)
    render("animation", anim, "--frames", "0-66x6", "--fps", "3", "-o",
           os.path.join(frames, "anim.#.png"))
    names = [os.path.join(frames, "anim.%04d.png" % f) for f in range(0, 67, 6)]
    sheet = os.path.join(SCRATCH, "animation_sheet.png")
    subprocess.run(["oiiotool"] + names
                   + ["--mosaic:pad=4", "4x3", "-o", sheet], check=True)
    install(sheet, os.path.join(OUT, "animation_sheet.png"))


if __name__ == "__main__":
    main()
