# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: docs/errors.md's troubleshooting transcripts, run.

Each `### ` symptom of the section "Troubleshooting" is made to happen
here, and its ```text transcripts are run in that condition and compared
with what they show, line for line:

* the plug-in not found: OIIO_LIBRARY_PATH names a folder without it (and
  LD_LIBRARY_PATH is unset), in a folder that holds a preset file
  `cumulus.gardner`; a control with the build's plug-in folder sees the
  `gardner : gardner` line the fix promises in `oiiotool --list-formats`;
* `python3` without the modules: `python3` is Debian's interpreter
  without its site packages (`/usr/bin/python3 -S`), where the bindings
  and numpy live;
* a TextureSystem's empty geterror(): the `>>>` transcript runs as a
  doctest with the plug-in found.

`$ ` lines are shell commands (stdout and stderr together); `>>> ` blocks
are Python.  A symptom the test cannot make happen fails.
"""

import doctest
import os
import re
import stat
import subprocess
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import gardner_e2e as e2e  # noqa: E402

t = e2e.Test("troubleshooting")
with open(os.path.join(e2e.SOURCE_DIR, "docs", "errors.md"),
          encoding="utf-8") as f:
    section = f.read().split("\n## Troubleshooting\n", 1)[-1]
symptoms = re.findall(r"^### (.+?)\n(.*?)(?=^### |\Z)", section, re.S | re.M)
t.check("docs/errors.md has a troubleshooting section with symptoms",
        len(symptoms) >= 3, [s for s, _ in symptoms])

empty = t.path("no-plugins")
os.mkdir(empty)
work = t.path("work")
os.mkdir(work)
with open(os.path.join(work, "cumulus.gardner"), "w") as f:
    f.write("seed = 3\n")
shims = t.path("shims")
os.mkdir(shims)
with open(os.path.join(shims, "python3"), "w") as f:
    f.write('#!/bin/sh\nexec /usr/bin/python3 -S "$@"\n')
os.chmod(os.path.join(shims, "python3"), stat.S_IRWXU)


def environment(symptom):
    env = dict(os.environ)
    env.pop("LD_LIBRARY_PATH", None)
    if "does not exist" in symptom:
        env["OIIO_LIBRARY_PATH"] = empty
    elif "python3" in symptom:
        env["PATH"] = shims + os.pathsep + env["PATH"]
    else:
        return None
    return env


def run_shell(label, block, env):
    """Each `$ ` command of `block` against the lines after it."""
    for m in re.finditer(r"^\$ (.*)\n((?:(?!\$ ).*\n)*)", block, re.M):
        command, want = m.group(1), m.group(2)
        p = subprocess.run(["bash", "-c", command + " 2>&1"], cwd=work,
                           env=env, stdout=subprocess.PIPE, text=True,
                           timeout=60)
        t.check("%s: `%s` prints what the docs show" % (label, command),
                p.stdout == want, "got:\n%s\nwant:\n%s" % (p.stdout, want))


def run_python(label, block):
    test = doctest.DocTestParser().get_doctest(
        block, {"oiio": e2e.oiio}, label, "docs/errors.md", 0)
    out = []
    runner = doctest.DocTestRunner(verbose=False)
    runner.run(test, out=out.append)
    t.check("%s: the Python transcript gives what the docs show (%d "
            "examples)" % (label, len(test.examples)),
            test.examples and runner.failures == 0, "".join(out))


for symptom, body in symptoms:
    blocks = re.findall(r"^```text\n(.*?)^```", body, re.S | re.M)
    t.check("%s: a transcript" % symptom, blocks)
    for block in blocks:
        if block.startswith("$ "):
            env = environment(symptom)
            if t.check("%s: the test can make it happen" % symptom, env):
                run_shell(symptom, block, env)
        elif block.startswith(">>> "):
            run_python(symptom, block)
        else:
            t.check("%s: a transcript of $ or >>> lines" % symptom, False,
                    block)

# The fix's check, with the plug-in found.
r = e2e.run(["oiiotool", "--list-formats"])
t.check("control: with the build's plug-in, oiiotool --list-formats lists "
        "'gardner : gardner'",
        re.search(r"^\s*gardner : gardner$", r.out, re.M), r)
t.check("docs/errors.md says so", "lists `gardner : gardner`" in section)
for symptom, _ in symptoms:
    env = environment(symptom)
    if env and "does not exist" in symptom:
        p = subprocess.run(["oiiotool", "--list-formats"], env=env,
                           stdout=subprocess.PIPE, text=True)
        t.check("control: without it, --list-formats has no gardner",
                "gardner" not in p.stdout and "bmp" in p.stdout)

t.finish()
