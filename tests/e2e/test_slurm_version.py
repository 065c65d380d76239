#!/usr/bin/python3
# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""`gardner-slurm --version` prints the project's version as the other
programs do: the one line `project(gardner VERSION X.Y.Z)` of
CMakeLists.txt gives, on stdout, exit 0.  The script is not built, so it
asks the gardner-composite it runs; here in an installed tree's layout
(the script with gardner-composite beside it in a scratch bin/) and from
the source tree (which finds build/).  Without a gardner-composite to ask
it exits 1 saying so; with an extra argument it is a usage error (exit 2).
No Slurm is needed.
"""

import os
import re
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import gardner_e2e as e2e  # noqa: E402
import composite_e2e as ce  # noqa: E402

t = e2e.Test("test_slurm_version")
SCRIPT = os.path.join(e2e.SOURCE_DIR, "tools", "gardner-slurm")
VERSION = re.search(r"project\(gardner VERSION ([0-9.]+)",
                    open(os.path.join(e2e.SOURCE_DIR,
                                      "CMakeLists.txt")).read()).group(1)
CLEAN = {"PATH": "/usr/bin:/bin"}


def slurm(script, *args):
    saved = dict(os.environ)
    try:
        os.environ.clear()
        os.environ.update(CLEAN)
        return e2e.run([script] + list(args))
    finally:
        os.environ.clear()
        os.environ.update(saved)


# An installed tree: bin/gardner-slurm beside bin/gardner-composite.
bin_dir = t.path("bin")
os.makedirs(bin_dir)
shutil.copy2(SCRIPT, os.path.join(bin_dir, "gardner-slurm"))
os.symlink(ce.COMPOSITE, os.path.join(bin_dir, "gardner-composite"))
r = slurm(os.path.join(bin_dir, "gardner-slurm"), "--version")
t.check("installed layout: --version prints %s, exit 0" % VERSION,
        r.rc == 0 and r.out == VERSION + "\n" and r.err == "", r)
r2 = e2e.run([ce.COMPOSITE, "--version"])
t.check("... the same line as gardner-composite --version",
        r2.rc == 0 and r2.out == r.out, r2)

# The source tree's script, when its build/ is the one tested.
if os.path.realpath(ce.BUILD_DIR) == os.path.realpath(
        os.path.join(e2e.SOURCE_DIR, "build")):
    r = slurm(SCRIPT, "--version")
    t.check("source tree: --version prints %s" % VERSION,
            r.rc == 0 and r.out == VERSION + "\n", r)

r = slurm(os.path.join(bin_dir, "gardner-slurm"), "--version", "extra")
t.check("--version with an argument: exit 2, saying so",
        r.rc == 2 and r.err.startswith(
            "gardner-slurm: --version takes no arguments"), r)

# Alone, with no gardner-composite on PATH: nothing to ask.
alone = t.path("alone")
os.makedirs(alone)
shutil.copy2(SCRIPT, os.path.join(alone, "gardner-slurm"))
r = slurm(os.path.join(alone, "gardner-slurm"), "--version")
t.check("no gardner-composite to ask: exit 1, saying so",
        r.rc == 1 and r.out == "" and r.err.startswith(
            "gardner-slurm: --version: the version is gardner-composite's"),
        r)

r = slurm(os.path.join(bin_dir, "gardner-slurm"), "--help")
t.check("--help lists --version", r.rc == 0 and "--version" in r.out, r)
t.finish()
