# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""The programs' man pages, made by the build from their --help (help2man,
tools/man/), render and hold what --help says.

For each program of help_e2e.PROGRAMS, build/tools/man/PROGRAM.1:

* `man -l` renders it (exit 0, nothing on stderr) with the sections NAME
  (naming the program), SYNOPSIS (its Usage: line), DESCRIPTION and
  EXAMPLES;
* its EXAMPLES section holds every example command line of `--help`,
  each on a line of its own in a constant-width font, as help2man sets a
  `$ ` line, and unfilled (tools/man/examples.cmake): at 80 columns in
  UTF-8 each is still one line, as --help prints it.
test_install checks that `cmake --install` puts them in share/man/man1.
"""

import os
import re
import subprocess

import gardner_e2e as e2e
import help_e2e

t = e2e.Test("test_man_pages")
MAN_DIR = os.path.join(help_e2e.BUILD_DIR, "tools", "man")
# 80 columns in UTF-8, as a terminal shows the page: an example must still
# be one line, with ASCII hyphens (not U+2010), to be copied from it.
# man and troff are no programs of ours: a sanitizer build's preloaded
# runtime (which our instrumented programs need) is kept out of them
# (Debian's troff frees with the wrong operator, which ASan aborts on).
env = dict(os.environ, MANWIDTH="80", LC_ALL="C.UTF-8", MANPAGER="cat",
           PAGER="cat")
env.pop("LD_PRELOAD", None)


def roff_text(line):
    """A roff source line as the text it sets: no font escapes, \\- as -."""
    line = re.sub(r"\\f(\(..|\[[^]]*\]|.)", "", line)
    return line.replace("\\-", "-").replace("\\&", "").replace("\\e", "\\")


for name, path in sorted(help_e2e.PROGRAMS.items()):
    page = os.path.join(MAN_DIR, name + ".1")
    if not t.check("%s.1 is built" % name, os.path.isfile(page),
                   "missing: %s (help2man installed? see tools/man/)"
                   % page):
        continue
    r = subprocess.run(["man", "-l", page], capture_output=True, text=True,
                       env=env)
    t.check("man -l %s.1 renders it" % name,
            r.returncode == 0 and r.stdout and not r.stderr.strip(),
            r.stderr[-800:])
    text = r.stdout
    headings = re.findall(r"^([A-Z][A-Z ]+)$", text, re.M)
    for h in ("NAME", "SYNOPSIS", "DESCRIPTION", "EXAMPLES"):
        t.check("%s.1 has the section %s" % (name, h), h in headings,
                headings)
    t.check("%s.1's NAME names the program" % name,
            re.search(r"^NAME\n\s+%s +- +\S" % re.escape(name), text, re.M),
            text[:400])
    t.check("%s.1's SYNOPSIS starts with the program" % name,
            re.search(r"^SYNOPSIS\n\s+%s " % re.escape(name), text, re.M),
            text[:800])

    helptext = subprocess.run([path, "--help"], capture_output=True,
                              text=True).stdout
    wanted = help_e2e.examples(helptext)
    source = open(page).read()
    section = source.split(".SH EXAMPLES", 1)[-1].split("\n.SH ", 1)[0]
    lines = [roff_text(l) for l in section.splitlines()]
    t.check("%s.1's EXAMPLES holds every example of --help, one a line (%d)"
            % (name, len(wanted)),
            wanted and all("$ " + w in lines for w in wanted),
            [w for w in wanted if "$ " + w not in lines])
    t.check("%s.1's examples are rendered on lines of their own" % name,
            all(re.search(r"^\s+\$ %s$" % re.escape(w), text, re.M)
                for w in wanted),
            text[text.find("EXAMPLES"):][:1500])
t.finish()
