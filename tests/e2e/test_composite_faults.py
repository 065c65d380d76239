# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: faults around a render.  The memory estimate refuses a
render above the limit (half the physical memory, or --max-memory) and
says how much it needs; a render killed with SIGKILL halfway leaves the
previous output byte-identical; SIGINT stops a render and removes its
temporary files; an output whose folder is a file, is missing or cannot
be written (/proc), and a full disk (a 64 KiB tmpfs, when this process may
mount one) each give a clear error and leave no file behind.

CI runs as root, so a chmod'ed folder would still be writable: the
unwritable cases use paths no process can write to.
"""

import os
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import gardner_e2e as e2e  # noqa: E402
import composite_e2e as ce  # noqa: E402

t = e2e.Test("composite_faults")

out_dir = t.path("out")
os.makedirs(out_dir)
EXR = os.path.join(out_dir, "clouds.exr")
PNG = os.path.join(out_dir, "clouds.png")
r = ce.composite("--default-scene", "-q", "--res", "160x90", "-o", EXR,
                 "-o", PNG)
t.check("a first render writes both outputs", r.rc == 0, r)
before = {p: e2e.file_bytes(p) for p in (EXR, PNG)}


def outputs_untouched(label):
    t.check("%s: the previous outputs are byte-identical" % label,
            all(e2e.file_bytes(p) == b for p, b in before.items()))


def no_temporaries(label):
    left = sorted(os.listdir(out_dir))
    t.check("%s: no temporary left" % label,
            left == ["clouds.exr", "clouds.png"], left)


# The memory estimate.
r = ce.composite("--default-scene", "-q", "--res", "65536x65536", "-o", EXR)
t.check("65536x65536 default scene: refused (exit 1)", r.rc == 1, r)
t.check("... the message says how much it needs and how to raise the limit",
        "the render needs about" in r.err and "GiB" in r.err
        and "half of the physical memory" in r.err
        and "--max-memory" in r.err, r.err)
outputs_untouched("65536x65536")
r = ce.composite("--default-scene", "-q", "--res", "160x90",
                 "--max-memory", "100K", "-o", EXR)
t.check("--max-memory 100K below the estimate: refused, the limit named",
        r.rc == 1 and "more than the limit of 0.1 MiB" in r.err, r)
outputs_untouched("--max-memory 100K")
r = ce.composite("--default-scene", "-q", "--res", "160x90",
                 "--max-memory", "1G", "-o", t.path("big_limit.exr"))
t.check("--max-memory 1G: renders", r.rc == 0
        and os.path.isfile(t.path("big_limit.exr")), r)
for bad in ("0", "-5", "12Q", "G", "99999999999T", ""):
    r = ce.composite("--default-scene", "-q", "--max-memory", bad, "-o", EXR)
    t.check("--max-memory %r: a usage error naming the option" % bad,
            r.rc == 2 and "--max-memory: '%s' is not a size" % bad in r.err, r)

# SIGKILL halfway: nothing can clean up, but the rename has not happened,
# so the previous outputs are untouched.  The render is made long enough
# (4x4 samples) that 0.3 s after the start it is still rendering.
args = [ce.COMPOSITE, "--default-scene", "-q", "--res", "640x360",
        "--samples", "4", "-o", EXR, "-o", PNG]
p = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
time.sleep(0.3)
still_running = p.poll() is None
p.send_signal(signal.SIGKILL)
p.wait()
t.check("SIGKILL: the render was still running when killed", still_running)
t.check("SIGKILL: killed by the signal (exit %d)" % p.returncode,
        p.returncode == -signal.SIGKILL)
outputs_untouched("SIGKILL")
for name in os.listdir(out_dir):  # the killed run's temporaries, by design
    if name.startswith("."):
        os.remove(os.path.join(out_dir, name))

# SIGINT: the render stops, its temporaries are removed.
p = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
time.sleep(0.3)
still_running = p.poll() is None
p.send_signal(signal.SIGINT)
_, err = p.communicate()
t.check("SIGINT: the render was still running when interrupted",
        still_running)
t.check("SIGINT: exits non-zero (exit %d)" % p.returncode,
        p.returncode != 0, err)
no_temporaries("SIGINT")
outputs_untouched("SIGINT")

# Folders that cannot take the output.
a_file = t.path("a_file")
with open(a_file, "w") as f:
    f.write("not a folder\n")
for label, path, needle in (
        ("an output whose folder is a file", os.path.join(a_file, "x.exr"),
         "is not a folder"),
        ("an output in a missing folder", t.path("missing", "x.exr"),
         "does not exist"),
        ("an output in /proc", "/proc/gardner-x.exr", None)):
    r = ce.composite("--default-scene", "-q", "--res", "32x18", "-o", path)
    t.check("%s: exit 1, the output named" % label,
            r.rc == 1 and ("-o " + path) in r.err, r)
    if needle:
        t.check("%s: says %r" % (label, needle), needle in r.err, r.err)
    t.check("%s: no file written" % label, not os.path.exists(path))
t.check("/proc: no temporary left there",
        not any(n.startswith(".gardner-x.exr") for n in os.listdir("/proc")))

# A full disk: a 64 KiB tmpfs cannot hold a 640x360 EXR.
full = t.path("full")
os.makedirs(full)
mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs",
                          full], stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE)
if mounted.returncode != 0:
    print("SKIP full disk: cannot mount a small tmpfs here (%s)"
          % mounted.stderr.decode("utf-8", "replace").strip())
else:
    try:
        with open(os.path.join(full, "clouds.exr"), "wb") as f:
            f.write(b"previous")
        r = ce.composite("--default-scene", "-q", "--res", "640x360",
                         "--type", "float", "--compression", "none",
                         "-o", os.path.join(full, "clouds.exr"))
        t.check("full disk: exit 1, the output named",
                r.rc == 1 and "clouds.exr" in r.err, r)
        t.check("full disk: the previous file is untouched, no temporary",
                sorted(os.listdir(full)) == ["clouds.exr"]
                and e2e.file_bytes(os.path.join(full, "clouds.exr"))
                == b"previous", os.listdir(full))
    finally:
        subprocess.run(["umount", full])

t.finish()
