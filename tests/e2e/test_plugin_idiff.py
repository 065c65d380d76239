#!/usr/bin/python3
# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0
"""Reference images against idiff, with OpenImageIO's testsuite thresholds.

For a few small textures, the reference is the model evaluated by the
independent numpy implementation (gardner_spec.py) and written as an
OpenEXR; the plug-in's image is written by oiiotool; idiff compares them
with `-fail 0.004 -failpercent 0.02` (OpenImageIO's testsuite thresholds).
A reference of another seed must fail the same comparison, so the check
can fail.
"""

import os

import numpy as np
import OpenImageIO as oiio

import gardner_e2e as e2e
import gardner_spec as spec

THRESHOLDS = ["-fail", "0.004", "-failpercent", "0.02"]

t = e2e.Test("plugin_idiff")


def write_exr(path, T, TR):
    """(T, TR) as a 2-channel float OpenEXR."""
    h, w = T.shape
    s = oiio.ImageSpec(w, h, 2, "float")
    s.channelnames = ("T", "TR")
    out = oiio.ImageOutput.create(path)
    ok = out.open(path, s)
    ok = ok and out.write_image(
        np.dstack([T, TR]).astype(np.float32))
    out.close()
    return ok


names = ["gardner:res=96x64",
         "gardner:res=96x64:seed=3:aa=box:window=-2,-1,5,3",
         "gardner:res=80x80:seed=12:terms=auto:lacunarity=2.3:fx=0.7:fy=1.6",
         "gardner:res=64x48:seed=7:aa=truncate:gain=0.6:t1=0.4:d=0.1"]

for k, name in enumerate(names):
    got = t.path("got%d.exr" % k)
    ref = t.path("ref%d.exr" % k)
    wrong = t.path("wrong%d.exr" % k)
    r = e2e.oiiotool(name, "-d", "float", "-o", got)
    if not t.check("oiiotool %s -o got.exr exits 0" % name, r.rc == 0, r):
        continue
    T, TR = spec.image_for_name(name)
    t.check("reference for %s written" % name, write_exr(ref, T, TR))
    r = e2e.idiff(*THRESHOLDS, got, ref)
    t.check("idiff %s %s: the plug-in matches the model reference"
            % (" ".join(THRESHOLDS), name), r.rc == 0, r.out + r.err)
    # The same comparison against another seed's reference must fail.
    other = name + ":seed=99"
    T2, TR2 = spec.image_for_name(other)
    write_exr(wrong, T2, TR2)
    r = e2e.idiff(*THRESHOLDS, got, wrong)
    t.check("idiff refuses %s against the reference of %s" % (name, other),
            r.rc != 0, r.out + r.err)

t.finish()
