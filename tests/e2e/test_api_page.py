# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""docs/api.md's code is the library client's code (tests/library_client/),
so the page cannot drift from a program that builds and runs
(test_library_install builds the client against the installed library
and holds its numbers to the plug-in's).

The client's files mark regions `// [api.md NAME]` (`#` in CMake) to
`// [api.md end]`; the page quotes one with a line
`<!-- tests/library_client/FILE [api.md NAME] -->` followed by a fenced
code block.  Each quoted block equals its region (dedented) line for line,
every region is quoted exactly once, and every quote names a region.
"""

import os
import re

import gardner_e2e as e2e

t = e2e.Test("test_api_page")
SRC = e2e.SOURCE_DIR
CLIENT = "tests/library_client"
PAGE = os.path.join(SRC, "docs", "api.md")


def regions(path, comment):
    """{name: dedented text} of the marked regions of a file."""
    out = {}
    text = open(os.path.join(SRC, path)).read()
    pat = (r"^[ \t]*%s \[api\.md (\w+)\]\n(.*?)^[ \t]*%s \[api\.md end\]$"
           % (re.escape(comment), re.escape(comment)))
    for name, body in re.findall(pat, text, re.S | re.M):
        lines = body.rstrip("\n").split("\n")
        indent = min(len(l) - len(l.lstrip()) for l in lines if l.strip())
        t.check("%s: region %s is marked once" % (path, name),
                name not in out)
        out[name] = "\n".join(l[indent:] for l in lines)
    return out


wanted = {}
for f, comment in (("client.cpp", "//"), ("CMakeLists.txt", "#")):
    for name, body in regions(os.path.join(CLIENT, f), comment).items():
        wanted[(os.path.join(CLIENT, f), name)] = body
for name in ("keys", "texture", "point", "footprint", "plane", "scene",
             "cmake"):
    t.check("the client marks the region %s" % name,
            any(n == name for (_, n) in wanted), sorted(wanted))

page = open(PAGE, encoding="utf-8").read() if os.path.isfile(PAGE) else ""
t.check("docs/api.md exists", page)
quotes = re.findall(r"^<!-- (\S+) \[api\.md (\w+)\] -->\n```\w*\n(.*?)\n```$",
                    page, re.S | re.M)
seen = []
for path, name, block in quotes:
    key = (path, name)
    seen.append(key)
    if not t.check("api.md quotes %s [%s], a region of the client"
                   % (path, name), key in wanted, sorted(wanted)):
        continue
    t.check("api.md's block %s [%s] is the client's code" % (path, name),
            block == wanted[key],
            "page:\n%s\nclient:\n%s" % (block, wanted[key]))
for key in sorted(wanted):
    t.check("the client's region %s [%s] is quoted once by api.md" % key,
            seen.count(key) == 1, seen)
t.check("every marker line of api.md is followed by its code block",
        len(quotes) == len(re.findall(r"^<!-- \S+ \[api\.md ", page, re.M)))
t.finish()
