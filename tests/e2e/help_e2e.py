# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""The programs whose --help ends with examples, and the examples read from
it (test_help_examples.py runs them; test_man_pages.py finds them in the
man pages made from --help).

An example is a line of the `Examples:` paragraph that starts, after its
indent, with `$ ` (help2man's mark of an example, which it sets in a
constant-width font); the paragraph ends at the first line that is not
indented (or at the end of the text).
"""

import os

import gardner_e2e as e2e

BUILD_DIR = os.environ.get("GARDNER_BUILD_DIR",
                           os.path.join(e2e.SOURCE_DIR, "build"))

# Each program: its path in the build (the Slurm front end is a script of
# the source tree).
PROGRAMS = {
    "gardner-composite": os.path.join(BUILD_DIR, "tools", "gardner-composite",
                                      "gardner-composite"),
    "gardner-aa": os.path.join(BUILD_DIR, "tools", "gardner-aa",
                               "gardner-aa"),
    "gardner-bench": os.path.join(BUILD_DIR, "tools", "gardner-bench",
                                  "gardner-bench"),
    "gardner-povray": os.path.join(BUILD_DIR, "tools", "gardner-povray",
                                   "gardner-povray"),
    "gardner-slurm": os.path.join(e2e.SOURCE_DIR, "tools", "gardner-slurm"),
}


def examples(help_text):
    """The example command lines of a --help text, in order ([] when it has
    no `Examples:` paragraph)."""
    lines = help_text.splitlines()
    if "Examples:" not in lines:
        return []
    out = []
    for line in lines[lines.index("Examples:") + 1:]:
        if line.strip() and not line.startswith("  "):
            break
        if line.lstrip().startswith("$ "):
            out.append(line.lstrip()[2:])
    return out
