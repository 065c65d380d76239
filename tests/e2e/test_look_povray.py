# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: the physically based reference of docs/look.md.
gardner-povray writes the default scene's cumulus group as POV-Ray media;
POV-Ray renders it (80x45); its outline matches gardner's ellipsoid
outline (every ellipsoid opaque) at IoU >= 0.95, so the camera mapping
(POV-Ray's left-handed frame, explicit vectors) and the ellipsoids'
matrices are right; measure.py's figures are finite and in range; the
exporter's errors name the option.
"""

import json
import math
import os
import re
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import gardner_e2e as e2e  # noqa: E402
import composite_e2e as ce  # noqa: E402

t = e2e.Test("look_povray")
EXPORT = os.path.join(ce.BUILD_DIR, "tools", "gardner-povray",
                      "gardner-povray")
MEASURE = os.path.join(e2e.SOURCE_DIR, "tools", "gardner-povray",
                       "measure.py")
t.check("povray is installed (Debian package povray)",
        shutil.which("povray") is not None)
t.check("gardner-povray is built", os.path.isfile(EXPORT))
if shutil.which("povray") and os.path.isfile(EXPORT):
    out = t.path("m.json")
    r = e2e.run([sys.executable, MEASURE, "default", "--layer", "cumulus",
                 "--res", "80x45", "--samples", "4", "--build",
                 ce.BUILD_DIR, "--work", t.path("work"), "--json", out],
                timeout=120)
    t.check("measure.py runs", r.rc == 0, r)
    if r.rc == 0:
        m = json.load(open(out))
        t.check("the outlines match at IoU >= 0.95 (%.4f)" % m["iou"],
                m["iou"] >= 0.95)
        t.check("correlations are finite and positive (%.3f, %.3f)"
                % (m["corr"], m["corr_blur"]),
                0 < m["corr"] <= 1 and 0 < m["corr_blur"] <= 1)
        t.check("POV-Ray's sun-facing half is the brighter (%.3f)"
                % m["ratio_p"], m["ratio_p"] > 1)
    r = e2e.run([EXPORT, "--default-scene", "--layer", "nope", "-o",
                 t.path("x.pov")])
    t.check("an unknown layer is refused, naming it",
            r.rc != 0 and "--layer nope" in r.err
            and not os.path.exists(t.path("x.pov")), r)
    r = e2e.run([EXPORT, "--default-scene", "--sigma", "0", "-o",
                 t.path("x.pov")])
    t.check("--sigma 0 is refused", r.rc != 0 and "--sigma" in r.err
            and "> 0" in r.err, r)
    r = e2e.run([EXPORT, "--default-scene", "--rez", "8x8", "-o",
                 t.path("x.pov")])
    t.check("an unknown option: usage error, exit 2, in the tools' words",
            r.rc == 2 and r.err.startswith(
                "gardner-povray: unknown option '--rez'")
            and "(see gardner-povray --help)" in r.err
            and not os.path.exists(t.path("x.pov")), r)
    r = e2e.run([EXPORT, "--default-scene", "-o"])
    t.check("an option without its value: exit 2, naming it",
            r.rc == 2 and r.err.startswith("gardner-povray: -o needs a value"),
            r)
    # The default media samples are look.md's "within about 1 %" (640),
    # not the 10 it calls half the signal off.
    r = e2e.run([EXPORT, "--default-scene", "--layer", "cumulus", "-o",
                 t.path("default.pov")])
    pov = open(t.path("default.pov")).read() if r.rc == 0 else ""
    t.check("by default the media take 640 samples per interval",
            re.search(r"\bsamples 640, 640\b", pov) is not None, r)
    r = e2e.run([EXPORT, "--help"])
    t.check("--help lists every option",
            r.rc == 0 and all(o in r.out for o in (
                "-o", "--default-scene", "--layer", "--sigma", "--samples",
                "--res", "--version")), r)
    version = re.search(r"project\(gardner VERSION ([0-9.]+)",
                        open(os.path.join(e2e.SOURCE_DIR,
                                          "CMakeLists.txt")).read()).group(1)
    r = e2e.run([EXPORT, "--version"])
    t.check("--version prints the project's version (%s)" % version,
            r.rc == 0 and r.out.strip() == version, r)
t.finish()
