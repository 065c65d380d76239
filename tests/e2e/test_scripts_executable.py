#!/usr/bin/python3
# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""Every tracked file whose first line is a `#!` shebang is executable in
git (mode 100755), so that the docs' `tools/gardner-povray/measure.py ...`
runs as written in a fresh clone.  A module that is only imported (such
as tools/gardner-aa/aa_table.py) has no shebang and stays 100644.

The modes and contents are git's (`git ls-files -s`, the index's blobs),
not the work tree's, because a clone gets git's.  Exits 77 (skipped) when
the source tree is not a git checkout or git is not installed.
"""

import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.environ.get("GARDNER_SOURCE_DIR",
                     os.path.dirname(os.path.dirname(HERE)))


def git(*args, **kwargs):
    return subprocess.run(["git", "-C", SRC] + list(args),
                          capture_output=True, **kwargs)


if shutil.which("git") is None:
    print("SKIP: git is not installed")
    sys.exit(77)
inside = git("rev-parse", "--is-inside-work-tree")
if inside.returncode != 0 or inside.stdout.strip() != b"true":
    print("SKIP: %s is not a git checkout" % SRC)
    sys.exit(77)

# "MODE OBJECT STAGE\tPATH" per file; symlinks (120000) and submodules
# (160000) have no mode bits of their own.
listing = git("ls-files", "-s", "-z", check=True).stdout.split(b"\0")
files = []
for entry in filter(None, listing):
    meta, path = entry.split(b"\t", 1)
    mode, obj, _stage = meta.split()
    if mode in (b"100644", b"100755"):
        files.append((mode.decode(), obj.decode(), path.decode()))

# The first two bytes of each blob, through one `git cat-file --batch`.
request = "".join(obj + "\n" for _mode, obj, _path in files).encode()
out = git("cat-file", "--batch", input=request, check=True).stdout
starts = []
pos = 0
for _ in files:
    header_end = out.index(b"\n", pos)
    size = int(out[pos:header_end].split()[2])
    starts.append(out[header_end + 1:header_end + 1 + min(size, 2)])
    pos = header_end + 1 + size + 1

scripts = [(mode, path) for (mode, _obj, path), start in zip(files, starts)
           if start == b"#!"]
wrong = [path for mode, path in scripts if mode != "100755"]
print("%d tracked files, %d with a shebang" % (len(files), len(scripts)))
# The check can see a shebang at all (this file has one).
own = os.path.relpath(os.path.abspath(__file__), SRC)
ok = any(path == own for _mode, path in scripts) or own.startswith("..")
if not ok:
    print("FAIL: %s itself was not seen as a script" % own)
for path in wrong:
    print("FAIL: %s starts with #! but is 100644 in git "
          "(git update-index --chmod=+x %s)" % (path, path))
if wrong or not ok:
    sys.exit(1)
print("PASS: every script with a shebang is 100755")
