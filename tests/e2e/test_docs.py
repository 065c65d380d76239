# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""The repository stands alone: its documentation can be followed from a
clone and nothing in it points outside.

* every relative link in README.md and docs/*.md resolves to a file or
  folder of the repository (an `#anchor` of a Markdown file must be one of
  its headings, as GitHub makes them);
* every `model.md §N` cited anywhere (code, tests, docs) is a heading of
  docs/model.md (`## N. Title` or `### N Title`);
* no text in the repository names a path outside it (the shared SPEC, the
  development machine's folders);
* no page states a count of tests (it goes stale as tests are added);
* README.md is a front page: at most 300 lines, and no time in minutes
  (the full gardner-aa run's is stated once, in docs/aa.md).
"""

import os
import re
import subprocess

import gardner_e2e

t = gardner_e2e.Test("test_docs")
SRC = gardner_e2e.SOURCE_DIR

r = subprocess.run(["git", "-C", SRC, "ls-files", "--cached", "--others",
                    "--exclude-standard"], capture_output=True, text=True)
t.check("git ls-files works in the source tree", r.returncode == 0, r.stderr)
files = [f for f in r.stdout.splitlines()
         if os.path.isfile(os.path.join(SRC, f))]


def text_of(f):
    try:
        with open(os.path.join(SRC, f), encoding="utf-8") as fh:
            return fh.read()
    except (UnicodeDecodeError, OSError):
        return None  # binary (images, EXR)


def anchors(markdown):
    """GitHub's anchors of a Markdown text's headings."""
    out, seen = set(), {}
    in_code = False
    for line in markdown.splitlines():
        if line.startswith("```"):
            in_code = not in_code
        if in_code:
            continue
        m = re.match(r"#{1,6}\s+(.*)", line)
        if not m:
            continue
        a = m.group(1).strip().lower()
        a = re.sub(r"[^\w\- ]", "", a).replace(" ", "-")
        n = seen.get(a, 0)
        seen[a] = n + 1
        out.add(a if n == 0 else "%s-%d" % (a, n))
    return out


# ---- relative links of the Markdown pages ------------------------------------

pages = ["README.md"] + sorted(f for f in files if f.startswith("docs/")
                               and f.endswith(".md") and "/" not in f[5:])
t.check("docs/ holds Markdown pages", len(pages) > 1, pages)
link_re = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")


def link_problems(page, text):
    """(target, problem) for each relative link of `text`, a page at
    `page` (a path relative to the repository), that does not resolve."""
    problems, count = [], 0
    body = re.sub(r"```.*?```", "", text, flags=re.S)  # not in code blocks
    for target in link_re.findall(body):
        if re.match(r"[a-z]+:", target) or target.startswith("//"):
            continue  # a URL
        count += 1
        path, _, anchor = target.partition("#")
        full = (os.path.normpath(os.path.join(SRC, os.path.dirname(page),
                                              path))
                if path else os.path.join(SRC, page))
        if not (full + os.sep).startswith(os.path.realpath(SRC) + os.sep):
            problems.append((target, "points outside the repository"))
        elif not os.path.exists(full):
            problems.append((target, "does not resolve"))
        elif anchor and full.endswith(".md") and os.path.isfile(full):
            if anchor not in anchors(open(full, encoding="utf-8").read()):
                problems.append((target, "names no heading of %s"
                                 % os.path.relpath(full, SRC)))
    return problems, count


checked = 0
for page in pages:
    problems, count = link_problems(page, text_of(page))
    checked += count
    for target, problem in problems:
        t.check("%s: link '%s' resolves" % (page, target), False, problem)
t.check("the pages have relative links to check", checked > 20, checked)
t.check("control: the link check finds a missing page, a link out of the "
        "repository and a missing heading",
        [p for _, p in link_problems(
            "README.md", "[a](docs/no-such-page.md) [b](../elsewhere.md) "
            "[c](README.md#no-such-heading) [d](README.md)")[0]]
        == ["does not resolve", "points outside the repository",
            "names no heading of README.md"])

# ---- model.md § citations ----------------------------------------------------

model = text_of("docs/model.md") or ""
t.check("docs/model.md exists", bool(model))
headings = set()
for m in re.finditer(r"^#{2,4}\s+(\d+(?:\.\d+)*)[.\s]", model, re.M):
    headings.add(m.group(1))
t.check("docs/model.md numbers sections 1 to 9 as the model does",
        {str(i) for i in range(1, 10)} <= headings, sorted(headings))
cite_re = re.compile(r"model\.md\s+§+\s*((?:\d+(?:\.\d+)*)"
                     r"(?:\s*(?:,|-|–|and|or)\s*§?\d+(?:\.\d+)*)*)")
cited = {}
for f in files:
    text = text_of(f)
    if not text:
        continue
    for m in cite_re.finditer(text):
        for number in re.findall(r"\d+(?:\.\d+)*", m.group(1)):
            cited.setdefault(number, f)
t.check("the repository cites model.md sections", len(cited) >= 10,
        sorted(cited))
for number, where in sorted(cited.items()):
    t.check("model.md §%s (cited in %s) is a heading of docs/model.md"
            % (number, where), number in headings)

# ---- nothing outside the repository is named ---------------------------------

outside = re.compile(r"\.\./shared|/work/|SPEC\.md|shared/SPEC")
for f in files:
    if f == "tests/e2e/test_docs.py":
        continue  # the patterns themselves
    text = text_of(f)
    if not text:
        continue
    for n, line in enumerate(text.splitlines(), 1):
        if outside.search(line):
            t.check("%s:%d names no path outside the repository" % (f, n),
                    False, line.strip()[:160])

# ---- No counts that go stale -------------------------------------------------
# The suite's size changes with every test added ("282 tests" stayed while
# it grew to 329): the pages say what is tested, never how many.

stale = re.compile(r"\b\d+ (?:tests|test cases|checks|bad scenes)\b")
t.check("control: the count pattern finds '(282 tests)'",
        stale.search("The whole suite (282 tests) takes"))
for page in pages:
    for n, line in enumerate((text_of(page) or "").splitlines(), 1):
        m = stale.search(line)
        if m:
            t.check("%s:%d states no count of tests ('%s')"
                    % (page, n, m.group(0)), False, line.strip()[:160])

# ---- README.md is a front page -------------------------------------------------

lines = (text_of("README.md") or "").count("\n")
t.check("README.md has at most 300 lines", lines <= 300, "%d lines" % lines)
# Figures live in docs/ and are stated once: the README states no time in
# minutes (it said 2 for the full gardner-aa run while aa.md said 3).
readme_minutes = re.findall(r"^.*\b\d+(?:\.\d+)? minutes?\b.*$",
                            text_of("README.md") or "", re.M)
t.check("README.md states no time in minutes (docs/ does, once)",
        not readme_minutes, readme_minutes)
aa_minutes = re.findall(r"gardner-aa --out out/aa\s+# about \d+ minutes",
                        text_of("docs/aa.md") or "")
t.check("docs/aa.md states the full gardner-aa run's time",
        len(aa_minutes) == 1, aa_minutes)
t.finish()
