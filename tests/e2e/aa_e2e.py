# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0
"""What the gardner-aa tests share: where the tool is and how to run it."""

import os
import subprocess
import sys

import gardner_e2e as e2e

BUILD = os.environ.get("GARDNER_BUILD_DIR",
                       os.path.join(e2e.SOURCE_DIR, "build"))
TOOL = os.path.join(BUILD, "tools", "gardner-aa", "gardner-aa")

if not os.path.isfile(TOOL):
    print("FATAL: %s not found (build the gardner-aa target)" % TOOL)
    sys.exit(2)


def tool_env():
    """The environment for gardner-aa: under the sanitizer build the
    test's environment turns leak detection off for the uninstrumented
    programs; gardner-aa is ours and keeps it on."""
    env = os.environ.copy()
    own = env.get("GARDNER_OWN_ASAN_OPTIONS")
    if own:
        env["ASAN_OPTIONS"] = own
    return env


def run_tool(args, timeout=240):
    """Run gardner-aa with `args`; a gardner_e2e.Result."""
    p = subprocess.run([TOOL] + list(args), stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, timeout=timeout,
                       env=tool_env())
    return e2e.Result([TOOL] + list(args), p.returncode,
                      p.stdout.decode("utf-8", "replace"),
                      p.stderr.decode("utf-8", "replace"))
