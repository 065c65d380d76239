# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: every class of bad scene (and bad command line) makes
gardner-composite exit non-zero with a message that names the JSON path and
what is expected, and leaves the existing output files byte-identical, with
no temporary file left beside them.
"""

import copy
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import gardner_e2e as e2e  # noqa: E402
import composite_e2e as ce  # noqa: E402

t = e2e.Test("composite_errors")

GOOD = {
    "camera": {"position": [0, 0, 0], "look_at": [0, 10, 0], "vfov": 40,
               "resolution": [32, 24]},
    "sun": {"azimuth": 30, "elevation": 40},
    "layers": [
        {"name": "sky", "type": "plane", "altitude": 100, "fx": 0.01,
         "fy": 0.01},
        {"name": "puffs", "type": "ellipsoids", "t2": 0.5,
         "ellipsoids": [
             {"center": [0, 10, 0], "radii": [1, 1, 1]},
             {"center": [1, 12, 0], "radii": [1, 2, 1], "gain": 0.5},
             {"q": [1, 1, 1, 0, 0, 0, 0, -24, 0, 143]},
         ]},
    ],
}

out_dir = t.path("out")
os.makedirs(out_dir)
EXR, PNG = os.path.join(out_dir, "out.exr"), os.path.join(out_dir, "out.png")
good = ce.write_scene(t, "good.json", GOOD)
r = ce.composite(good, "-q", "-o", EXR, "-o", PNG)
t.check("the good scene renders", r.rc == 0, r)
before = {p: e2e.file_bytes(p) for p in (EXR, PNG)}


def mutate(fn):
    s = copy.deepcopy(GOOD)
    fn(s)
    return s


def expect_error(label, scene, *needles, args=(), rc=1):
    """Run a bad scene; check the exit code, the message, the outputs."""
    path = ce.write_scene(t, "bad.json", scene)
    r = ce.composite(path, "-q", "-o", EXR, "-o", PNG, *args)
    msg = r.err.strip().splitlines()[0] if r.err.strip() else ""
    t.check("%s: exits %d" % (label, rc), r.rc == rc, r)
    t.check("%s: says %s" % (label, " ... ".join(repr(n) for n in needles)),
            all(n in r.err for n in needles), r.err)
    t.check("%s: the outputs are untouched and no temporary is left (%s)"
            % (label, msg[:150]),
            all(e2e.file_bytes(p) == b for p, b in before.items())
            and sorted(os.listdir(out_dir)) == ["out.exr", "out.png"],
            os.listdir(out_dir))


def set_(path, value):
    """A mutation that sets s[path...] = value (path a list of keys)."""
    def fn(s):
        o = s
        for k in path[:-1]:
            o = o[k]
        o[path[-1]] = value
    return fn


def delete(path):
    def fn(s):
        o = s
        for k in path[:-1]:
            o = o[k]
        del o[path[-1]]
    return fn


# JSON itself.
expect_error("invalid JSON", '{"camera": {"position": [0, 0, 0],}',
             "invalid JSON", "line 1")
expect_error("a key given twice",
             json.dumps(GOOD)[:-1] + ', "sun": {"elevation": 10}}',
             "sun: key given twice")
expect_error("not an object at the top", "[1, 2]", "expected an object")

# Unknown keys, at every level.
expect_error("unknown top-level key", mutate(set_(["lights"], [])),
             "lights: unknown key 'lights'; expected one of camera, sun")
expect_error("unknown camera key", mutate(set_(["camera", "fov"], 40)),
             "camera.fov: unknown key 'fov'; did you mean 'vfov'? Expected "
             "one of position")
expect_error("unknown layer key",
             mutate(set_(["layers", 0, "seeds"], 3)),
             "layers[0].seeds: unknown key 'seeds'; did you mean 'seed'?",
             "terms, fx")
expect_error("unknown ellipsoid key",
             mutate(set_(["layers", 1, "ellipsoids", 1, "radius"], 2)),
             "layers[1].ellipsoids[1].radius: unknown key 'radius'; did you "
             "mean 'radii'?")

# Wrong types.
expect_error("camera.vfov a string",
             mutate(set_(["camera", "vfov"], "wide")),
             'camera.vfov: "wide" is not a number; expected a number of '
             "degrees in (0, 180)")
expect_error("a model key as a string that spells a number",
             mutate(set_(["layers", 0, "gain"], "0.5")),
             "layers[0].gain: expected a JSON number, not the string")
expect_error("a model key with an array",
             mutate(set_(["layers", 0, "fx"], [1, 2])),
             "layers[0].fx: expected a single value, not an array, got [1,2]")
expect_error("a model key with a one-number array",
             mutate(set_(["layers", 0, "fx"], [1])),
             "layers[0].fx: expected a single value, not an array, got [1]")
expect_error("a vector model key as a string",
             mutate(set_(["layers", 1, "color"], "1,1,1")),
             'layers[1].color: expected an array of 3 numbers, got "1,1,1"')
expect_error("a vector model key with two numbers",
             mutate(set_(["layers", 1, "color"], [1, 1])),
             "layers[1].color:", "has 2 components",
             "three comma-separated numbers")
expect_error("layers not an array", mutate(set_(["layers"], {})),
             "layers: expected a non-empty array")

# Out of range, through the model's own validator (set_param).
expect_error("a layer model key out of range",
             mutate(set_(["layers", 0, "gain"], 1.5)),
             "layers[0].gain: 1.5 is out of range; expected a number in "
             "(0, 1)")
expect_error("an ellipsoid's override out of range",
             mutate(set_(["layers", 1, "ellipsoids", 1, "terms"], 17)),
             "layers[1].ellipsoids[1].terms: 17 is out of range; expected "
             "an integer from 1 to 16, or 'auto'")
expect_error("an aa mode that does not exist",
             mutate(set_(["layers", 0, "aa"], "blur")),
             'layers[0].aa: "blur" is not a mode',
             "none, truncate, fade, box")
expect_error("camera.resolution of zero",
             mutate(set_(["camera", "resolution"], [0, 24])),
             "camera.resolution: expected two integers")
expect_error("sun elevation out of range",
             mutate(set_(["sun", "elevation"], 120)),
             "sun.elevation: 120 is out of range; expected a number of "
             "degrees in [-90, 90]")
expect_error("camera pitch out of range, in the plug-in's words",
             mutate(lambda s: (s["camera"].pop("look_at"),
                               s["camera"].update(heading=0, pitch=90.5))),
             "camera.pitch: 90.5 is out of range; expected a number of "
             "degrees in [-90, 90]")

# Not an ellipsoid.
expect_error("radii not positive",
             mutate(set_(["layers", 1, "ellipsoids", 1, "radii"], [1, 0, 1])),
             "layers[1].ellipsoids[1].radii: expected three numbers > 0")
expect_error("radii of two numbers",
             mutate(set_(["layers", 1, "ellipsoids", 0, "radii"], [1, 1])),
             "layers[1].ellipsoids[0].radii: expected three numbers > 0")
expect_error("q a hyperboloid",
             mutate(set_(["layers", 1, "ellipsoids", 2, "q"],
                         [1, 1, -1, 0, 0, 0, 0, 0, 0, -1])),
             "layers[1].ellipsoids[2].q: not an ellipsoid",
             "hyperboloid")
expect_error("q empty (no real points)",
             mutate(set_(["layers", 1, "ellipsoids", 2, "q"],
                         [1, 1, 1, 0, 0, 0, 0, 0, 0, 1])),
             "layers[1].ellipsoids[2].q: not an ellipsoid", "empty")
expect_error("q of nine numbers",
             mutate(set_(["layers", 1, "ellipsoids", 2, "q"], [1] * 9)),
             "layers[1].ellipsoids[2].q: expected ten numbers")
expect_error("q and center together",
             mutate(set_(["layers", 1, "ellipsoids", 2, "center"], [0, 0, 0])),
             "layers[1].ellipsoids[2]: give q or center/radii/rotation")

# Missing or conflicting keys.
expect_error("no camera", mutate(delete(["camera"])),
             "scene: missing key 'camera'")
expect_error("a plane without altitude",
             mutate(delete(["layers", 0, "altitude"])),
             "layers[0]: missing key 'altitude'")
expect_error("an unknown layer type",
             mutate(set_(["layers", 0, "type"], "torus")),
             "layers[0].type: expected \"plane\", \"ellipsoids\", \"cluster\", \"field\" or \"ground\", got \"torus\"")
expect_error("two layers of one name",
             mutate(set_(["layers", 1, "name"], "sky")),
             "layers[1].name: layer name \"sky\" is used twice")
expect_error("a layer name unusable in EXR channels",
             mutate(set_(["layers", 1, "name"], "my.layer")),
             "layers[1].name: expected a name of letters, digits")
expect_error("look_at and heading together",
             mutate(set_(["camera", "heading"], 10)),
             "camera: give look_at or heading/pitch/roll, not both")
expect_error("background with two kinds",
             mutate(set_(["background"], {"color": [0, 0, 0],
                                          "gradient": {}})),
             "background: expected exactly one of color, gradient, image")

# A camera that sees nothing, or cannot be built.
expect_error("look_at equal to position",
             mutate(set_(["camera", "look_at"], [0, 0, 0])),
             "camera: look_at equals position")
expect_error("camera looking away from everything",
             mutate(set_(["camera", "look_at"], [0, -10, -50])),
             "camera: sees nothing")
expect_error("up parallel to the view",
             mutate(set_(["camera", "look_at"], [0, 0, 10])),
             "camera: the up vector is zero or parallel")

# Colour.
expect_error("an unknown working space",
             mutate(set_(["color"], {"working_space": "Linear P3"})),
             "color.working_space: 'Linear P3' is not a colour space",
             "ACEScg")
expect_error("an unknown view",
             mutate(set_(["color"], {"view": "Filmic"})),
             "color.view: 'Filmic' is not a view of display 'sRGB - Display'",
             "ACES 1.0 - SDR Video")
expect_error("an unknown display from the command line", GOOD,
             "--display: 'P3' is not a display", args=("--display", "P3"))
expect_error("an unknown look", mutate(set_(["color"], {"look": "Warm"})),
             "color.look: 'Warm' is not a look")
# A missing plate is named by the path tried: its name in the scene
# resolved against the scene file's folder (here the test's folder).
expect_error("a missing background image",
             mutate(set_(["background"], {"image": "plates/nope.png",
                                          "colorspace": "sRGB - Texture"})),
             "background.image: cannot read '%s': No such file or directory"
             % t.path("plates", "nope.png"))
# ... also when the scene is named relative to the current folder.
scenes = t.path("scenes")
os.makedirs(scenes, exist_ok=True)
ce.write_scene(t, os.path.join("scenes", "plate.json"),
               mutate(set_(["background"], {"image": "plates/nope.png",
                                            "colorspace": "sRGB - Texture"})))
r = e2e.run([ce.COMPOSITE, os.path.join("scenes", "plate.json"), "-q", "-o",
             EXR], cwd=t.dir)
t.check("a missing plate of a scene named relatively: exit 1, the absolute "
        "path tried",
        r.rc == 1 and r.err == "gardner-composite: scenes/plate.json: "
        "background.image: cannot read '%s': No such file or directory\n"
        % os.path.realpath(os.path.join(scenes, "plates", "nope.png")), r)
expect_error("an unknown plate colour space",
             mutate(set_(["background"], {"image": "gardner:res=8x8",
                                          "colorspace": "Kodak"})),
             "background.colorspace: 'Kodak' is not a colour space")
expect_error("a colour space for a colour background",
             mutate(set_(["background"], {"color": [0, 0, 0],
                                          "colorspace": "ACEScg"})),
             "background.colorspace: only a background image")

# The command line (usage errors exit 2).
expect_error("--samples 0", GOOD, "--samples: '0' is not an integer",
             args=("--samples", "0"), rc=2)
expect_error("--type double", GOOD, "--type: 'double'",
             args=("--type", "double"), rc=2)
expect_error("an unsupported output type", GOOD,
             "-o " + t.path("out", "x.bmp") + ": unsupported output type "
             "'.bmp'; expected .exr (scene-linear) or .png, .jpg, .tif "
             "(display-referred)\n(see gardner-composite --help)",
             args=("-o", t.path("out", "x.bmp")), rc=2)
expect_error("a mistyped extension, whatever the scene", "not JSON",
             "-o out.exrr: unsupported output type '.exrr'",
             args=("-o", "out.exrr"), rc=2)
expect_error("the same output twice", GOOD,
             "-o %s: given twice\n(see gardner-composite --help)" % PNG,
             args=("-o", PNG), rc=2)
expect_error("an output in a missing folder", GOOD,
             "does not exist", args=("-o", t.path("nowhere", "x.exr")))
r = ce.composite("-q", "-o", EXR)
t.check("no scene: a usage error (exit 2)",
        r.rc == 2 and "no scene" in r.err, r)
r = ce.composite(t.path("missing.json"), "-q", "-o", EXR)
t.check("a missing scene file: exit 1, named",
        r.rc == 1 and "missing.json: cannot read the scene file" in r.err, r)
t.check("after all that, the outputs are still byte-identical",
        all(e2e.file_bytes(p) == b for p, b in before.items()))

# Interrupted runs: SIGTERM at any moment (rendering, writing, renaming)
# leaves no temporary, and each output is its old bytes or a whole image.
import signal  # noqa: E402
import subprocess  # noqa: E402
import time  # noqa: E402

for delay in (0.2, 0.5, 0.8, 1.1, 1.4):
    p = subprocess.Popen([ce.COMPOSITE, "--default-scene", "-q", "--res",
                          "1280x720", "-o", EXR, "-o", PNG],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(delay)
    p.send_signal(signal.SIGTERM)
    p.wait()
    left = sorted(os.listdir(out_dir))
    whole = True
    for path, old in before.items():
        if e2e.file_bytes(path) != old:
            try:
                e2e.read_image(path)
            except Exception:
                whole = False
    t.check("SIGTERM after %.1f s (exit %d): no temporary left, each output "
            "old or whole" % (delay, p.returncode),
            left == ["out.exr", "out.png"] and whole, left)
    for path, old in before.items():  # put the old files back
        with open(path, "wb") as f:
            f.write(old)

t.finish()
