# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""The README's shell blocks do what the README says, run as a new user
would: in order, in a fresh copy of the repository, after the quick start.

A block is runnable when the line `<!-- runnable -->` stands right before
its ```sh fence.  The test copies the repository's files (as git lists them)
to a scratch folder, links its build/ to this build (the quick start's
build, already made), runs `tools/quickstart.sh demo` there (nothing to
install or build: it renders the default scene into out/), then runs each
runnable block with `bash -e -o pipefail` from the copy's root, with no
OIIO_LIBRARY_PATH in the environment (a block that needs the plug-in must
say how it is found).  Each block must exit 0 and leave every file its
commands name with `-o`/`-otex` (without a frame wildcard).
"""

import os
import re
import shutil
import subprocess

import gardner_e2e

t = gardner_e2e.Test("test_readme_blocks")
SRC = gardner_e2e.SOURCE_DIR
BUILD = os.path.dirname(gardner_e2e.PLUGIN_DIR)

readme = open(os.path.join(SRC, "README.md"), encoding="utf-8").read()
blocks = re.findall(r"^<!-- runnable -->[ \t]*\n```(?:sh|bash)[ \t]*\n(.*?)^```",
                    readme, re.S | re.M)
t.check("README.md has runnable shell blocks", len(blocks) >= 3, len(blocks))
fences = re.findall(r"^```(?:sh|bash)\s*$", readme, re.M)
print("README.md: %d runnable blocks of %d shell blocks"
      % (len(blocks), len(fences)))

# A fresh copy: the files git knows (tracked, and new ones not ignored).
clone = t.path("clone")
r = subprocess.run(["git", "-C", SRC, "ls-files", "--cached", "--others",
                    "--exclude-standard", "-z"], capture_output=True)
t.check("git ls-files works in the source tree", r.returncode == 0)
for rel in r.stdout.decode().split("\0"):
    src = os.path.join(SRC, rel)
    if not rel or not os.path.isfile(src):
        continue
    dst = os.path.join(clone, rel)
    os.makedirs(os.path.dirname(dst), exist_ok=True)
    shutil.copy2(src, dst)
os.symlink(BUILD, os.path.join(clone, "build"))

env = {k: v for k, v in os.environ.items()
       if k not in ("OIIO_LIBRARY_PATH", "OCIO")}
env["GARDNER_BUILD"] = os.path.join(clone, "build")


def bash(script, what, timeout=300):
    try:
        p = subprocess.run(["bash", "-e", "-o", "pipefail", "-c", script],
                           cwd=clone, env=env, capture_output=True,
                           text=True, timeout=timeout)
        return p.returncode, p.stdout + p.stderr
    except subprocess.TimeoutExpired:
        return -1, "%s: timed out after %d s" % (what, timeout)


rc, out = bash("bash tools/quickstart.sh demo", "quickstart demo")
t.check("tools/quickstart.sh demo runs in the copy", rc == 0, out[-2000:])
for f in ("out/clouds.exr", "out/clouds.png", "out/sky.exr", "out/sky.png"):
    t.check("the demo wrote %s" % f, os.path.isfile(os.path.join(clone, f)))

for n, block in enumerate(blocks, 1):
    first = block.strip().splitlines()[0] if block.strip() else ""
    rc, out = bash(block, "block %d" % n)
    t.check("README block %d (%s) exits 0" % (n, first[:60]), rc == 0,
            out[-2500:])
    # The files the block says it writes.
    text = re.sub(r"\\\n", " ", block)
    for name in re.findall(r"(?:^|\s)-o(?:tex)?\s+(\S+)", text):
        if re.search(r"[#@%{$*]", name) or name == "-":
            continue  # a frame wildcard or a variable: not one file
        t.check("README block %d wrote %s" % (n, name),
                os.path.exists(os.path.join(clone, name)))
t.finish()
