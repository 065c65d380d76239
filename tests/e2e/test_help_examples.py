# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""Every program's --help ends with example command lines, and each works.

For each program (help_e2e.PROGRAMS): `--help` exits 0 and ends with an
`Examples:` paragraph of at least two command lines, at least one of them
the program's own; then its examples run, in order, with `sh -c` in a
fresh folder (a later line may read what an earlier one wrote) with the
build's programs first on PATH, and each exits 0 and writes the files its
`-o` and `--out` options and `> FILE` redirections name.  The examples are written to
be cheap (small sizes, a few frames), so they run as they are printed.
"""

import os
import shlex
import subprocess

import gardner_e2e as e2e
import help_e2e

t = e2e.Test("test_help_examples")
env = dict(os.environ)
env["PATH"] = os.pathsep.join(
    [os.path.dirname(p) for p in help_e2e.PROGRAMS.values()]
    + [env.get("PATH", "/usr/bin:/bin")])
env["HOME"] = t.path()  # POV-Ray may write its user settings there


def outputs(line):
    """The files an example line says it writes: each -o FILE and > FILE
    (a frame wildcard # stands for frames 1, 2, ...: the first is
    checked)."""
    words = shlex.split(line, comments=False)
    if "--" in words:
        words = words[:words.index("--")]
    if "--dry-run" in words:
        return []
    files = [w[2:] for w in words if w.startswith("+O")]  # POV-Ray's
    for k, w in enumerate(words[:-1]):
        if w in ("-o", ">"):
            files.append(words[k + 1].replace("#", "0001"))
        if w == "--out":  # gardner-aa's folder
            files.append(os.path.join(words[k + 1], "table.txt"))
    return files


for name, path in sorted(help_e2e.PROGRAMS.items()):
    r = subprocess.run([path, "--help"], capture_output=True, text=True,
                       env=env)
    t.check("%s --help exits 0" % name, r.returncode == 0, r.stderr[-500:])
    lines = help_e2e.examples(r.stdout)
    t.check("%s --help ends with an Examples: paragraph of two or more "
            "command lines" % name, len(lines) >= 2, r.stdout[-1500:])
    t.check("%s --help has examples of itself" % name,
            any(l.split()[0] == name for l in lines), lines)
    work = t.path(name)
    os.makedirs(work)
    for line in lines:
        p = subprocess.run(["sh", "-c", line], cwd=work, env=env,
                           capture_output=True, text=True, timeout=600)
        t.check("%s's example exits 0: %s" % (name, line),
                p.returncode == 0,
                "exit %d\n%s" % (p.returncode, (p.stdout + p.stderr)[-1500:]))
        for f in outputs(line):
            full = os.path.join(work, f)
            t.check("%s's example wrote %s" % (name, f),
                    os.path.isfile(full) and os.path.getsize(full) > 0)
t.finish()
