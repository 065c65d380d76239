# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0
"""The layers of the house: lib/ (the model, gardner/*.h, and the scene
library, gardner/scene/*.h) knows no plug-in, tool or command line; the
plug-in builds on lib; each program in tools/ is a front end to the
libraries and tools/common, and no program includes or links another
program's code.  Checked on the sources: every quoted #include, and every
target_link_libraries() of the tools' CMakeLists against the targets each
folder defines.  And one naming convention (README, Layout): files and
folders in snake_case, but for the names a program or a standard fixes."""

import os
import re

import gardner_e2e as e2e

t = e2e.Test("layering")
SRC = e2e.SOURCE_DIR
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
SOURCES = (".cpp", ".h", ".inc", ".in")


def sources(folder):
    for root, _, files in os.walk(os.path.join(SRC, folder)):
        for f in sorted(files):
            if f.endswith(SOURCES):
                yield os.path.join(root, f)


def includes(path):
    with open(path, encoding="utf-8") as f:
        return INCLUDE.findall(f.read())


def rel(path):
    return os.path.relpath(path, SRC)


# lib/: only its own headers (path-prefixed), never a plug-in's or a tool's.
bad = []
for path in sources("lib"):
    for inc in includes(path):
        if os.path.isfile(os.path.join(os.path.dirname(path), inc)):
            continue  # a kernel beside its file (isa_builds.inc)
        if not inc.startswith("gardner/") or not os.path.isfile(
                os.path.join(SRC, "lib", inc)):
            bad.append("%s includes \"%s\"" % (rel(path), inc))
t.check("lib/ includes only lib/'s own headers", not bad,
        "\n".join(bad))

# The model (lib/gardner/*) knows nothing of the scene library above it.
bad = ["%s includes \"%s\"" % (rel(p), inc) for p in sources("lib/gardner")
       if "/scene/" not in p for inc in includes(p)
       if inc.startswith("gardner/scene/")]
t.check("the model does not include the scene library", not bad,
        "\n".join(bad))

# tools/NAME/: its own files, tools/common/ and lib/; never another tool's.
tools_dir = os.path.join(SRC, "tools")
programs = sorted(d for d in os.listdir(tools_dir)
                  if os.path.isfile(os.path.join(tools_dir, d,
                                                 "CMakeLists.txt"))
                  and d != "common")
t.check("the programs are found (gardner-composite, gardner-aa, ...)",
        {"gardner-composite", "gardner-aa", "gardner-bench",
         "gardner-povray"} <= set(programs), programs)
for name in programs + ["common"]:
    bad = []
    for path in sources(os.path.join("tools", name)):
        here = os.path.dirname(path)
        for inc in includes(path):
            if os.path.isfile(os.path.join(here, inc)):
                continue  # its own folder
            if inc.startswith("common/") and os.path.isfile(
                    os.path.join(tools_dir, inc)):
                continue
            if inc.startswith("gardner/") and os.path.isfile(
                    os.path.join(SRC, "lib", inc)):
                continue
            bad.append("%s includes \"%s\"" % (rel(path), inc))
    t.check("tools/%s includes only its own files, tools/common and lib/"
            % name, not bad, "\n".join(bad))

# The CMake targets: each folder's own, and which the programs link.
ADD = re.compile(r"add_(?:library|executable)\(\s*([A-Za-z0-9_.:-]+)")
LINK = re.compile(r"target_link_libraries\(\s*([A-Za-z0-9_.:-]+)([^)]*)\)",
                  re.S)
owner = {}
for folder in ["lib", "plugin/gardner.imageio"] + [
        "tools/" + p for p in programs + ["common"]]:
    with open(os.path.join(SRC, folder, "CMakeLists.txt")) as f:
        for target in ADD.findall(f.read()):
            owner[target] = folder
allowed = {"lib", "tools/common"}
for name in programs:
    folder = "tools/" + name
    with open(os.path.join(SRC, folder, "CMakeLists.txt")) as f:
        text = f.read()
    bad = []
    for target, libs in LINK.findall(text):
        for lib in libs.split():
            where = owner.get(lib)
            if where and where != folder and where not in allowed:
                bad.append("%s links %s (%s)" % (target, lib, where))
    t.check("%s's targets link no other program's or the plug-in's code"
            % folder, not bad, "\n".join(bad))

# The scene library's public headers keep nlohmann's JSON to themselves.
with open(os.path.join(SRC, "lib", "CMakeLists.txt")) as f:
    public = re.search(r"set\(GARDNER_SCENE_HEADERS(.*?)\)", f.read(),
                       re.S).group(1).split()
t.check("the scene library installs its public headers",
        "gardner/scene/render.h" in public
        and "gardner/scene/scene.h" in public, public)
bad = []
for h in public:
    with open(os.path.join(SRC, "lib", h), encoding="utf-8") as f:
        text = f.read()
    if "nlohmann" in text:
        bad.append(h + " names nlohmann")
    for inc in INCLUDE.findall(text):
        if inc.startswith("gardner/scene/") and inc not in public:
            bad.append("%s includes the internal %s" % (h, inc))
t.check("no public scene header names nlohmann or an internal header",
        not bad, "\n".join(bad))

# One file-naming convention: snake_case (lower case, digits, _), each
# extension too.  The exceptions are names something else fixes: a folder or
# script named after the program it is (tools/gardner-composite,
# gardner-slurm), OpenImageIO's plug-in folder (gardner.imageio), CMake's
# and pkg-config's file names, and the names tools look for.
SNAKE = re.compile(r"^[a-z0-9_]+(\.[a-z0-9_]+)*$")
FIXED = {"CMakeLists.txt", "CMakePresets.json", "README.md", ".clang-format",
         ".gitignore", ".ci", "gardnerConfig.cmake.in", "gardner-scene.pc.in",
         "gardner.imageio"}
bad = []
for top in ("lib", "plugin", "tools", "tests", "docs", ".ci"):
    for root, dirs, files in os.walk(os.path.join(SRC, top)):
        dirs[:] = [d for d in dirs if d != "__pycache__"]
        for name in dirs + files:
            path = os.path.join(root, name)
            program = (os.path.dirname(path) == tools_dir
                       and name.startswith("gardner-"))
            if not (SNAKE.match(name) or name in FIXED or program):
                bad.append(rel(path))
t.check("every file and folder is named in snake_case (or as its program "
        "or a standard fixes it)", not bad, "\n".join(bad))

t.finish()
