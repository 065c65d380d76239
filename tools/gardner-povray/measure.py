#!/usr/bin/python3
# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""Hold a gardner render against a physically based one (docs/look.md).

Renders one ellipsoid layer of a scene with gardner-composite and, exported
by gardner-povray as homogeneous media of density σ, with a reference:
POV-Ray (`--reference povray`, the default: single scattering) or Blender's
Cycles (`--reference cycles`: multiple scattering, cycles.py reading the same
.pov), and prints the figures of docs/look.md:

* iou: the ellipsoid outlines (gardner's layer with every ellipsoid made
  opaque, t1 = t2 = -2) against the reference's non-black pixels;
* corr, corr_blur: Pearson correlation of luminance inside the silhouette
  (gardner's layer alpha > 0.5, or `--alpha`, and the reference non-black;
  gardner's colour un-premultiplied), raw and after a Gaussian blur of 1/16
  of the silhouette's width taken inside the mask (blur(x·m) / blur(m));
* ratio_g, ratio_ref (also ratio_p with POV-Ray): mean luminance of the
  sun-facing half of the silhouette over the other half, split through its
  centroid by the screen-projected sun direction, for gardner and for the
  reference;
* seconds_gardner, seconds_ref: both whole processes timed (NaN for the
  reference when --work already holds its render of the same .pov and
  options, which is then reused).

    measure.py SCENE.json|default --layer NAME [--reference povray|cycles]
               [--res 320x180] [--sigma 0.006] [--samples N] [--bounces 64]
               [--seed 0] [--alpha 0.5] [--work DIR] [--figure OUT.png]
               [--json OUT]
"""

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time

import numpy as np
import OpenImageIO as oiio

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
LUMA = np.array([0.2126, 0.7152, 0.0722])
# Each reference's default samples: the noise within about 1 % (docs/look.md).
POVRAY_SAMPLES = 640
CYCLES_SAMPLES = 20000


def tool(build, name):
    return os.path.join(build, "tools", name, name)


def read(path):
    buf = oiio.ImageBuf(path)
    if buf.has_error:
        raise RuntimeError("%s: %s" % (path, buf.geterror()))
    spec = buf.spec()
    return buf.get_pixels(oiio.FLOAT), list(spec.channelnames)


def run(cmd, **kw):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True, **kw)
    if r.returncode != 0:
        raise RuntimeError("%s failed (%d): %s" % (" ".join(cmd),
                                                   r.returncode, r.stderr))
    return r


def gardner_render(build, scene_path, res, out, extra=()):
    cmd = [tool(build, "gardner-composite"), scene_path, "-q", "--type",
           "float", "--res", res, "-o", out] + list(extra)
    t0 = time.monotonic()
    run(cmd)
    return time.monotonic() - t0


def same_render(done, text):
    """Whether `done` records a render of the .pov `text`.  The .pov's
    first line, a comment naming the scene file, is left out, so that a
    copy of the scene (a sweep of gardner's keys) reuses the render."""
    def body(t):
        return t.split("\n", 1)[1] if t.startswith("//") else t
    if not os.path.isfile(done):
        return False
    with open(done) as f:
        return body(f.read()) == body(text)


def povray_render(build, scene_path, layer, res, sigma, samples, work,
                  stem):
    pov = os.path.join(work, stem + ".pov")
    png = os.path.join(work, stem + ".png")
    w, h = res.split("x")
    t0 = time.monotonic()
    run([tool(build, "gardner-povray"), scene_path, "--layer", layer,
         "--res", res, "--sigma", str(sigma), "--samples", str(samples),
         "-o", pov])
    # A work folder that already holds the render of the same POV-Ray
    # scene (the media depend on the ellipsoids, sun and σ only, not on
    # gardner's model keys) keeps it: no time is reported then.
    done = pov + ".rendered"
    with open(pov) as f:
        text = f.read()
    if os.path.isfile(png) and same_render(done, text):
        return pov, png, float("nan")
    # Linear 16-bit PNG, no antialiasing (one ray per pixel, as gardner's
    # default), no display window.
    run(["povray", "-D", "-GA", "+W" + w, "+H" + h, "+I" + pov, "+O" + png,
         "+FN16", "File_Gamma=1.0", "Output_Alpha=off"], cwd=work)
    with open(done, "w") as f:
        f.write(text)
    return pov, png, time.monotonic() - t0


def cycles_render(build, scene_path, layer, res, sigma, samples, bounces,
                  seed, work, stem, segments=48):
    """Cycles' render of gardner-povray's .pov (cycles.py), as a float EXR."""
    pov = os.path.join(work, stem + ".pov")
    exr = os.path.join(work, stem + ".exr")
    t0 = time.monotonic()
    run([tool(build, "gardner-povray"), scene_path, "--layer", layer,
         "--res", res, "--sigma", str(sigma), "-o", pov])
    args = ["--res", res, "--samples", str(samples), "--bounces",
            str(bounces), "--seed", str(seed), "--segments", str(segments)]
    done = pov + ".rendered"
    with open(pov) as f:
        text = f.read() + " ".join(args)
    if os.path.isfile(exr) and same_render(done, text):
        return pov, exr, float("nan")
    # Blender is no program of ours: a sanitizer build's preloaded runtime
    # (which our instrumented programs need) is kept out of it.
    env = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}
    run(["blender", "-b", "--factory-startup", "--python",
         os.path.join(HERE, "cycles.py"), "--", pov, exr] + args, cwd=work,
        env=env)
    with open(done, "w") as f:
        f.write(text)
    return pov, exr, time.monotonic() - t0


def camera_of(pov_text):
    """location, direction, right, up of the exported camera."""
    vals = {}
    for key in ("location", "direction", "right", "up"):
        m = re.search(r"\n  %s <([^>]*)>" % key, pov_text)
        vals[key] = np.array([float(x) for x in m.group(1).split(",")])
    return vals, "orthographic" in pov_text.split("light_source")[0]


def project(cam, ortho, p, W, H):
    """Pixel position of world point p (gardner's and POV-Ray's camera)."""
    M = np.stack([cam["direction"], cam["right"], cam["up"]], axis=1)
    c = np.linalg.solve(M, p - cam["location"])
    x, y = (c[1], c[2]) if ortho else (c[1] / c[0], c[2] / c[0])
    return np.array([(x + 0.5) * W, (0.5 - y) * H])


def centres_of(pov_text):
    out = []
    for m in re.finditer(r"matrix <([^>]*)>", pov_text):
        v = [float(x) for x in m.group(1).split(",")]
        out.append(v[9:12])
    return np.array(out)


def gaussian_blur(img, sigma):
    """Separable Gaussian blur (zero outside the image)."""
    r = max(1, int(3 * sigma + 0.5))
    x = np.arange(-r, r + 1)
    k = np.exp(-0.5 * (x / sigma) ** 2)
    k /= k.sum()
    out = np.apply_along_axis(lambda v: np.convolve(v, k, mode="same"), 0,
                              img)
    return np.apply_along_axis(lambda v: np.convolve(v, k, mode="same"), 1,
                               out)


def outline_scene(scene, layer):
    """The scene with `layer`'s ellipsoids opaque to their outlines."""
    s = json.loads(json.dumps(scene))
    for l in s["layers"]:
        if l.get("name") == layer:
            for k in ("coverage",):
                l.pop(k, None)
            l.update({"t1": -2, "t2": -2, "d": 0.01})
            for e in l.get("ellipsoids", []):
                for k in ("t1", "t2", "d", "coverage"):
                    e.pop(k, None)
    return s


def measure(args):
    build = args.build
    work = args.work or tempfile.mkdtemp(prefix="gardner-look-")
    os.makedirs(work, exist_ok=True)
    if args.scene == "default":
        text = run([tool(build, "gardner-composite"),
                    "--print-default-scene"]).stdout
        scene_path = os.path.join(work, "default.json")
        with open(scene_path, "w") as f:
            f.write(text)
    else:
        scene_path = args.scene
    with open(scene_path) as f:
        scene = json.load(f)
    W, H = [int(v) for v in args.res.split("x")]
    g_exr = os.path.join(work, "gardner.exr")
    t_g = gardner_render(build, scene_path, args.res, g_exr)
    o_path = os.path.join(os.path.dirname(os.path.abspath(scene_path)),
                          ".outline-" + os.path.basename(scene_path))
    with open(o_path, "w") as f:
        json.dump(outline_scene(scene, args.layer), f)
    try:
        o_exr = os.path.join(work, "outline.exr")
        gardner_render(build, o_path, args.res, o_exr)
    finally:
        os.unlink(o_path)
    if args.reference == "cycles":
        pov, png, t_p = cycles_render(
            build, scene_path, args.layer, args.res, args.sigma,
            args.samples or CYCLES_SAMPLES, args.bounces, args.seed, work,
            "cycles", args.segments)
    else:
        pov, png, t_p = povray_render(
            build, scene_path, args.layer, args.res, args.sigma,
            args.samples or POVRAY_SAMPLES, work, "povray")
    with open(pov) as f:
        pov_text = f.read()

    g, names = read(g_exr)
    o, onames = read(o_exr)
    p, _ = read(png)
    ch = [names.index(args.layer + "." + c) for c in "RGBA"]
    g_rgb, g_a = g[..., ch[:3]], g[..., ch[3]]
    o_a = o[..., onames.index(args.layer + ".A")]
    p_lum = p[..., :3] @ LUMA
    g_lum = (g_rgb @ LUMA) / np.maximum(g_a, 1e-6)

    p_in = p_lum > 1e-3 * np.percentile(p_lum[p_lum > 0], 99) \
        if (p_lum > 0).any() else p_lum > 0
    o_in = o_a > 0.5
    iou = float((p_in & o_in).sum() / max(1, (p_in | o_in).sum()))

    m = (g_a > args.alpha) & p_in
    res = {"scene": args.scene, "layer": args.layer, "res": args.res,
           "reference": args.reference, "sigma": args.sigma, "iou": iou,
           "pixels": int(m.sum())}
    if m.sum() < 10:
        res.update({"corr": float("nan"), "corr_blur": float("nan")})
    else:
        res["corr"] = float(np.corrcoef(g_lum[m], p_lum[m])[0, 1])
        cols = np.nonzero(m.any(axis=0))[0]
        sigma_px = max(0.5, (cols[-1] - cols[0] + 1) / 16.0)
        mf = m.astype(np.float64)
        bm = gaussian_blur(mf, sigma_px)
        gb = gaussian_blur(np.where(m, g_lum, 0), sigma_px) / np.maximum(
            bm, 1e-9)
        pb = gaussian_blur(np.where(m, p_lum, 0), sigma_px) / np.maximum(
            bm, 1e-9)
        res["corr_blur"] = float(np.corrcoef(gb[m], pb[m])[0, 1])
        res["blur_px"] = sigma_px

        # The screen-projected sun direction at the layer's centre.
        cam, ortho = camera_of(pov_text)
        sun = np.array(scene.get("sun", {}).get("direction", [0, 0, 0]),
                       dtype=float)
        if not sun.any():
            su = scene.get("sun", {})
            az = np.radians(su.get("azimuth", 0))
            el = np.radians(su.get("elevation", 45))
            sun = np.array([np.sin(az) * np.cos(el),
                            np.cos(az) * np.cos(el), np.sin(el)])
        sun /= np.linalg.norm(sun)
        centres = centres_of(pov_text)
        c3 = centres.mean(axis=0)
        span = np.ptp(centres, axis=0).max() + 1.0
        a = project(cam, ortho, c3, W, H)
        b = project(cam, ortho, c3 + sun * 0.05 * span, W, H)
        s2 = b - a
        s2 /= max(1e-12, np.linalg.norm(s2))
        yy, xx = np.nonzero(m)
        cen = np.array([xx.mean(), yy.mean()]) + 0.5
        side = (xx + 0.5 - cen[0]) * s2[0] + (yy + 0.5 - cen[1]) * s2[1] > 0
        lit = np.zeros_like(m)
        lit[yy[side], xx[side]] = True
        shadow = m & ~lit

        def ratio(lum):
            return float(lum[lit].mean() / max(1e-12, lum[shadow].mean())) \
                if lit.any() and shadow.any() else float("nan")
        res["ratio_g"] = ratio(g_lum)
        res["ratio_ref"] = ratio(p_lum)
        if args.reference == "povray":
            res["ratio_p"] = res["ratio_ref"]
        res["sun_screen"] = [float(s2[0]), float(s2[1])]
    res["seconds_gardner"] = t_g
    res["seconds_ref"] = t_p

    if args.figure:
        # gardner's layer over black beside POV-Ray's, POV-Ray scaled to
        # gardner's mean luminance inside the silhouette.
        k = (g_lum[m].mean() / max(1e-12, p_lum[m].mean())) if m.any() \
            else 1.0
        side_by_side = np.concatenate([g_rgb, p[..., :3] * k], axis=1)
        enc = np.where(side_by_side <= 0.0031308, 12.92 * side_by_side,
                       1.055 * np.power(np.maximum(side_by_side, 0),
                                        1 / 2.4) - 0.055)
        out = oiio.ImageBuf(oiio.ImageSpec(2 * W, H, 3, oiio.UINT8))
        out.set_pixels(oiio.ROI(), np.clip(enc, 0, 1).astype(np.float32))
        if not out.write(args.figure):
            raise RuntimeError(out.geterror())
    return res


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("scene", help="scene file, or \"default\" for the "
                    "built-in default scene")
    ap.add_argument("--layer", required=True)
    ap.add_argument("--res", default="320x180")
    ap.add_argument("--sigma", type=float, default=0.006)
    ap.add_argument("--reference", choices=("povray", "cycles"),
                    default="povray",
                    help="POV-Ray's single scattering (the default) or "
                    "Cycles' multiple scattering (blender)")
    ap.add_argument("--samples", type=int,
                    help="POV-Ray's media samples per interval (default "
                    "%d) or Cycles' samples per pixel (default %d): each "
                    "within ~1%%%% noise, docs/look.md"
                    % (POVRAY_SAMPLES, CYCLES_SAMPLES))
    ap.add_argument("--bounces", type=int, default=64,
                    help="Cycles' volume bounces (default 64)")
    ap.add_argument("--seed", type=int, default=0,
                    help="Cycles' sampling seed (default 0)")
    ap.add_argument("--segments", type=int, default=48,
                    help="Cycles' UV spheres' segments (default 48)")
    ap.add_argument("--alpha", type=float, default=0.5,
                    help="gardner's layer alpha above which a pixel is "
                    "inside the silhouette (default 0.5; a translucent "
                    "layer, as a plain cluster at the model's defaults, "
                    "needs less)")
    ap.add_argument("--build", default=os.environ.get(
        "GARDNER_BUILD_DIR", os.path.join(SOURCE, "build")))
    ap.add_argument("--work")
    ap.add_argument("--figure")
    ap.add_argument("--json")
    args = ap.parse_args()
    res = measure(args)
    text = json.dumps(res, indent=1)
    if args.json:
        with open(args.json, "w") as f:
            f.write(text + "\n")
    print(text)


if __name__ == "__main__":
    main()
