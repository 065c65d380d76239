# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""The library as a library: a program outside the project builds against
the installed tree and gets the same texture as the plug-in.

`cmake --install` into a scratch prefix, then tests/library_client/ (a
one-file program that evaluates T at a world point) is built three ways:
with CMake's find_package(gardner) against gardner::gardner (the shared
libgardner.so.0) and gardner::gardner_static, and with g++ and
`pkg-config --cflags --libs gardner`.  Each build does what docs/api.md
shows (test_api_page holds the page's code to the client's):

* T at a few plane-view pixel centres equals the plug-in's T of
  `gardner:res=8x8:seed=3:aa=none` there (float, so to 1e-6);
* T under the pixel's footprint (1/8 x 1/8) equals the plug-in's default
  `aa=box` pixel of `gardner:res=8x8:seed=3` (which differs from aa=none:
  the footprint matters);
* a 16x8 plane view rendered into the client's buffers equals the
  plug-in's `gardner:res=16x8:seed=3:terms=8`, T and TR, at every pixel;

and the shared build really loads the installed libgardner.so.0.
"""

import json
import os
import re
import subprocess

import gardner_e2e

t = gardner_e2e.Test("test_library_install")
BUILD = os.path.dirname(gardner_e2e.PLUGIN_DIR)
CLIENT = os.path.join(gardner_e2e.SOURCE_DIR, "tests", "library_client")
prefix = t.path("prefix")
libdir = os.path.join(prefix, "lib")


def run(args, what, env=None, cwd=None):
    r = subprocess.run(args, capture_output=True, text=True, env=env,
                       cwd=cwd)
    t.check(what, r.returncode == 0, (r.stdout + r.stderr)[-2000:])
    return r


run(["cmake", "--install", BUILD, "--prefix", prefix],
    "cmake --install into a scratch prefix")
for f in ("include/gardner/texture.h", "include/gardner/util/math.h",
          "include/gardner/version.h",
          "lib/libgardner.a", "lib/libgardner.so.0",
          "lib/cmake/gardner/gardnerConfig.cmake",
          "lib/cmake/gardner/gardnerConfigVersion.cmake",
          "lib/pkgconfig/gardner.pc"):
    t.check("installed %s" % f, os.path.exists(os.path.join(prefix, f)))
t.check("libgardner.so is a link to the versioned library",
        os.path.realpath(os.path.join(libdir, "libgardner.so")).endswith(
            "libgardner.so.0.1.0"))
r = subprocess.run(["objdump", "-p", os.path.join(libdir, "libgardner.so")],
                   capture_output=True, text=True)
t.check("the shared library's SONAME is libgardner.so.0",
        "SONAME               libgardner.so.0" in r.stdout, r.stdout[-500:])

# Sanitizer builds pass their runtime on to the client.
sanitize = []
cache = open(os.path.join(BUILD, "CMakeCache.txt")).read()
for line in cache.splitlines():
    if line.startswith("GARDNER_SANITIZE:") and line.split("=", 1)[1]:
        sanitize = ["-fsanitize=" + line.split("=", 1)[1]]
compiler = [l.split("=", 1)[1] for l in cache.splitlines()
            if l.startswith("CMAKE_CXX_COMPILER:")][0]

clients = {}
for kind, static in (("shared", "OFF"), ("static", "ON")):
    build = t.path("client-" + kind)
    run(["cmake", "-S", CLIENT, "-B", build, "-DCMAKE_PREFIX_PATH=" + prefix,
         "-DCMAKE_CXX_COMPILER=" + compiler,
         "-DCMAKE_CXX_FLAGS=" + " ".join(sanitize),
         "-DCMAKE_EXE_LINKER_FLAGS=" + " ".join(sanitize),
         "-DGARDNER_CLIENT_STATIC=" + static],
        "find_package(gardner) configures the client (%s)" % kind)
    run(["cmake", "--build", build], "the client builds against "
        "gardner::%s" % ("scene_static" if static == "ON" else "scene"))
    clients["cmake, " + kind] = os.path.join(build, "client")

env = dict(os.environ, PKG_CONFIG_PATH=os.path.join(libdir, "pkgconfig"))
flags = run(["pkg-config", "--cflags", "--libs", "gardner-scene"],
            "pkg-config --cflags --libs gardner-scene", env=env).stdout.split()
t.check("pkg-config names the installed include and lib folders",
        "-I" + os.path.join(prefix, "include") in flags
        and "-L" + libdir in flags and "-lgardner" in flags
        and "-lgardner_scene" in flags, flags)
exe = t.path("client-pkgconfig")
run([compiler, os.path.join(CLIENT, "client.cpp"), "-o", exe] + flags
    + sanitize + ["-Wl,-rpath," + libdir],
    "the client builds with pkg-config's flags")
clients["pkg-config"] = exe

# gardner::version() is the installed package's version (CMake's
# project(VERSION), written once).
config_version = open(os.path.join(
    libdir, "cmake", "gardner", "gardnerConfigVersion.cmake")).read()
package_version = re.search(r'set\(PACKAGE_VERSION "([^"]+)"\)',
                            config_version)
for name, exe in sorted(clients.items()):
    r = subprocess.run([exe, "--version"], capture_output=True, text=True)
    t.check("%s client: gardner::version() is gardnerConfigVersion.cmake's "
            "PACKAGE_VERSION" % name,
            package_version and r.returncode == 0
            and r.stdout == package_version.group(1) + "\n",
            (r.stdout + r.stderr, package_version))

r = subprocess.run(["ldd", clients["cmake, shared"]], capture_output=True,
                   text=True)
t.check("the shared client loads the installed libgardner.so.0",
        os.path.join(libdir, "libgardner.so.0") in r.stdout, r.stdout)
r = subprocess.run(["ldd", clients["cmake, static"]], capture_output=True,
                   text=True)
t.check("the static client needs no libgardner.so",
        "libgardner" not in r.stdout, r.stdout)

# The reference: the plug-in's T (world = texture space with the defaults;
# pixel (i, j) of 8x8 samples x = (i + 0.5)/8, y = (j + 0.5)/8).
img = gardner_e2e.read_image("gardner:res=8x8:seed=3:aa=none")
T = img.channel("T")
for name, exe in sorted(clients.items()):
    for (i, j) in ((0, 0), (3, 5), (7, 2)):
        x, y = (i + 0.5) / 8, (j + 0.5) / 8
        r = subprocess.run([exe, "seed=3", repr(x), repr(y)],
                           capture_output=True, text=True)
        ok = r.returncode == 0
        got = float(r.stdout) if ok else float("nan")
        t.check_close("%s client: T(%g, %g) equals the plug-in's pixel "
                      "(%d, %d)" % (name, x, y, i, j), got, float(T[j, i]),
                      1e-6)
# The footprint: a pixel of the 8x8 plane view is 1/8 wide, and the
# plug-in's default aa=box filters each term against it.
img = gardner_e2e.read_image("gardner:res=8x8:seed=3")
T_box = img.channel("T")
for name, exe in sorted(clients.items()):
    for (i, j) in ((0, 0), (3, 5), (7, 2)):
        x, y = (i + 0.5) / 8, (j + 0.5) / 8
        r = subprocess.run([exe, "--footprint", "0.125,0.125", "seed=3",
                            repr(x), repr(y)], capture_output=True, text=True)
        got = float(r.stdout) if r.returncode == 0 else float("nan")
        t.check_close("%s client: T(%g, %g) under a 1/8 x 1/8 footprint "
                      "equals the plug-in's aa=box pixel (%d, %d)"
                      % (name, x, y, i, j), got, float(T_box[j, i]), 1e-6)
t.check("control: the footprint matters at 8x8 (aa=box differs from "
        "aa=none by more than 0.01 somewhere)",
        float(abs(T_box - T).max()) > 0.01, float(abs(T_box - T).max()))

# The plane view into a buffer: every pixel's T and TR equal the plug-in's
# gardner:res=16x8 (its default window 0,0,2,1, as the client's).
img = gardner_e2e.read_image("gardner:res=16x8:seed=3:terms=8")
for name, exe in sorted(clients.items()):
    r = subprocess.run([exe, "--plane", "16x8", "seed=3", "terms=8"],
                       capture_output=True, text=True)
    lines = r.stdout.splitlines()
    ok = r.returncode == 0 and lines and lines[0] == "16 8" \
        and len(lines) == 1 + 16 * 8
    t.check("%s client: --plane 16x8 prints its size and 128 pixels" % name,
            ok, r.stdout[:200] + r.stderr)
    if ok:
        px = [[float(v) for v in l.split()] for l in lines[1:]]
        T_px = [[px[j * 16 + i][0] for i in range(16)] for j in range(8)]
        TR_px = [[px[j * 16 + i][1] for i in range(16)] for j in range(8)]
        t.check_close("%s client: the plane view's T equals the plug-in's"
                      % name, T_px, img.channel("T"), 1e-7)
        t.check_close("%s client: the plane view's TR equals the plug-in's"
                      % name, TR_px, img.channel("TR"), 1e-7)

r = subprocess.run([clients["pkg-config"], "gain=2", "0", "0"],
                   capture_output=True, text=True)
t.check("the client reports the library's own error for a bad key",
        r.returncode == 1 and "key 'gain'" in r.stderr, r.stderr)
# A scene through the installed scene library: the client's pixels are
# gardner-composite's (the same renderer, float EXR).
scene = {
    "camera": {"position": [0, 0, 0], "heading": 0, "pitch": 20,
               "vfov": 50, "resolution": [24, 16]},
    "sun": {"azimuth": 30, "elevation": 40},
    "background": {"color": [0.1, 0.2, 0.3]},
    "layers": [
        {"name": "sky", "type": "plane", "altitude": 3, "seed": 2},
        {"name": "cloud", "type": "ellipsoids", "seed": 5, "shadow_density": 0.5,
         "ellipsoids": [{"center": [0, 6, 2], "radii": [1.5, 1, 0.8]},
                        {"center": [1, 6.5, 2.3], "radii": [1, 1, 0.7]}]}]}
scene_path = t.path("scene.json")
with open(scene_path, "w") as f:
    json.dump(scene, f)
exr = t.path("scene.exr")
run([os.path.join(BUILD, "tools", "gardner-composite", "gardner-composite"),
     scene_path, "--type", "float", "-o", exr],
    "gardner-composite renders the client's scene")
img = gardner_e2e.read_image(exr)
for name, exe in sorted(clients.items()):
    got, want = [], []
    for (i, j) in ((12, 8), (3, 2), (20, 13)):
        r = subprocess.run([exe, "--scene", scene_path, str(i), str(j)],
                           capture_output=True, text=True)
        if r.returncode != 0:
            t.check("%s client: --scene runs" % name, False, r.stderr)
            break
        got.append([float(v) for v in r.stdout.split()])
        want.append([float(img.channel(c)[j, i]) for c in "RGBA"])
    else:
        t.check_close("%s client: a scene's pixels equal gardner-composite's"
                      % name, got, want, 1e-6)
        t.check("%s client: the scene shows a cloud (A > 0 at the centre)"
                % name, got[0][3] > 0, got)
r = subprocess.run([clients["pkg-config"], "--scene", t.path("none.json"),
                    "0", "0"], capture_output=True, text=True)
t.check("the client reports the scene library's error for a missing file",
        r.returncode == 1 and "none.json" in r.stderr
        and "cannot read the scene file" in r.stderr, r.stderr)

t.finish()
