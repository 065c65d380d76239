# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: bad `gardner:` names.  oiiotool and iinfo exit non-zero, the
plug-in's message ("gardner: ..." on stderr, because OpenImageIO 2.4 drops
plug-in errors on its try-all-readers path) names the key, quotes the value
and says what is accepted, and no output file is written or changed.
"""

import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import gardner_e2e as e2e  # noqa: E402

t = e2e.Test("oiiotool_errors")

# (pair appended to a valid name, key, value, texts the message must hold)
# The expected ranges are the model's (section 3, 5.3, 7, 8).  These go
# through oiiotool, one run each.
CASES = [
    ("foo=1", "foo", "foo=1",
     ["unknown key", "did you mean 'fov'? Expected one of", "res", "window",
      "seed", "gain"]),
    ("fx=abc", "fx", "abc", ["not a number", "> 0"]),
    ("gain=1.5", "gain", "1.5", ["out of range", "(0, 1)"]),
    ("fx=-1", "fx", "-1", ["out of range", "> 0"]),
    ("terms=17", "terms", "17", ["out of range", "1 to 16", "auto"]),
    ("res=0x5", "res", "0x5", ["out of range", "WxH"]),
    ("res=abc", "res", "abc", ["not of the form WxH"]),
    ("window=0,0,0,1", "window", "0,0,0,1", ["empty", "x0,y0,x1,y1"]),
    ("seed=", "seed", "", ["not an integer", "64-bit integer"]),
]

# More of the model's ranges, checked through the Python bindings in one
# child process (oiiotool starts slowly); the plug-in prints the same
# "gardner: " line there.
BINDING_CASES = [
    ("sede=3", "sede", "sede=3",
     ["unknown key 'sede' (in 'sede=3'); did you mean 'seed'? Expected one "
      "of preset, res, window"]),
    ("nosuchkey=1", "nosuchkey", "nosuchkey=1",
     ["unknown key 'nosuchkey' (in 'nosuchkey=1'); expected one of preset, "
      "res, window"]),
    ("fx=", "fx", "", ["not a number", "> 0"]),
    ("window=0,0,1", "window", "0,0,1", ["3 components", "x0,y0,x1,y1"]),
    ("terms=0", "terms", "0", ["out of range", "1 to 16"]),
    ("terms=2.5", "terms", "2.5", ["not an integer"]),
    ("res=64x", "res", "64x", ["WxH"]),
    ("res=2000000x1", "res", "2000000x1", ["out of range"]),
    ("window=0,1,2,1", "window", "0,1,2,1", ["empty", "y0 != y1"]),
    ("lacunarity=1", "lacunarity", "1", ["out of range", "> 1"]),
    ("c1=0", "c1", "0", ["out of range", "> 0"]),
    ("gain=0", "gain", "0", ["out of range", "(0, 1)"]),
    ("t0=-0.5", "t0", "-0.5", ["out of range", ">= 0", "auto"]),
    ("phase=-1", "phase", "-1", ["out of range", ">= 0"]),
    ("aa=blur", "aa", "blur", ["none", "truncate", "fade", "box"]),
    ("aa_cutoff=0", "aa_cutoff", "0", ["out of range", "> 0"]),
    ("d=0", "d", "0", ["out of range", "> 0"]),
    ("coverage=1.5", "coverage", "1.5", ["out of range", "[0, 1]"]),
    ("offset=1,2", "offset", "1,2", ["2 components", "x,y,z"]),
    ("wind=1,a,0", "wind", "1,a,0", ["not a number"]),
    ("fy=nan", "fy", "nan", ["finite"]),
    ("seed=1.5", "seed", "1.5", ["64-bit integer"]),
]

GOOD = "gardner:res=64x32:seed=3"


def bad_name(pair):
    """GOOD with `pair` in place of GOOD's pair of the same key: a key may
    appear once in a name."""
    key = pair.split("=", 1)[0]
    kept = [p for p in GOOD[len("gardner:"):].split(":")
            if p.split("=", 1)[0] != key]
    return "gardner:" + ":".join(kept + [pair])


def message_lines(err):
    return [l for l in err.splitlines() if l.startswith("gardner: ")]


def check_message(label, r, key, value, texts):
    lines = message_lines(r.err)
    if not t.check("%s: stderr has one 'gardner: ' line" % label,
                   len(lines) == 1, r):
        if not lines:
            return
    m = lines[0]
    want = ["'%s'" % key, "'%s'" % value] + texts
    missing = [w for w in want if w not in m]
    t.check("%s: message names key %r, value %r and says %s"
            % (label, key, value, texts), not missing,
            "missing %s in: %s" % (missing, m))


# Every bad name through oiiotool, a few at a time.
runs = [[e2e.OIIOTOOL, bad_name(pair), "-o", t.path("bad%02d.exr" % k)]
        for k, (pair, _, _, _) in enumerate(CASES)]
# In the "," separator form, a bad pair in the middle or at the end.
MORE = [("gardner:res=64x32,gain=1.5,seed=3", "gain", "1.5"),
        ("gardner:res=64x32,window=0,0,0,1", "window", "0,0,0,1")]
runs += [[e2e.OIIOTOOL, name, "-o", t.path("pos%d.exr" % k)]
         for k, (name, _, _) in enumerate(MORE)]
results = e2e.run_many(runs, cwd=t.dir)

for k, (pair, key, value, texts) in enumerate(CASES):
    r = results[k]
    t.check("oiiotool %s exits non-zero" % bad_name(pair), r.rc != 0, r)
    check_message("oiiotool %s" % pair, r, key, value, texts)
    t.check("oiiotool %s writes no output file" % pair,
            not os.path.exists(t.path("bad%02d.exr" % k)))

for k, (name, key, value) in enumerate(MORE):
    r = results[len(CASES) + k]
    t.check("oiiotool %s exits non-zero" % name, r.rc != 0, r)
    check_message("oiiotool %s" % name, r, key, value, [])
    t.check("oiiotool %s writes no output file" % name,
            not os.path.exists(t.path("pos%d.exr" % k)))

# An existing output file given to a failing run stays byte-identical.
existing = t.path("existing.exr")
r = e2e.oiiotool(GOOD, "-d", "float", "-o", existing)
# (also the control: a good name works, without a 'gardner: ' message)
t.check("control: no 'gardner: ' message for the good name %s" % GOOD,
        not message_lines(r.err), r.err)
if t.check("oiiotool %s -o existing.exr exits 0" % GOOD,
           r.rc == 0 and os.path.isfile(existing), r):
    before = e2e.file_bytes(existing)
    mtime = os.stat(existing).st_mtime_ns
    for pair in ("gain=1.5", "res=0x5"):
        r = e2e.oiiotool(bad_name(pair), "-d", "float", "-o", existing)
        t.check("failing oiiotool (%s) onto existing.exr exits non-zero"
                % pair, r.rc != 0, r)
        t.check("existing.exr is byte-identical after the failing run (%s)"
                % pair, e2e.file_bytes(existing) == before
                and os.stat(existing).st_mtime_ns == mtime)
    # Even when oiiotool would otherwise process other images first.
    r = e2e.oiiotool(GOOD, "-o", t.path("first.exr"),
                     GOOD + ":fx=-1", "-o", existing)
    t.check("oiiotool good -o first.exr bad -o existing.exr exits non-zero",
            r.rc != 0, r)
    t.check("existing.exr unchanged after a failing second input",
            e2e.file_bytes(existing) == before)

# iinfo on bad names.
by_pair = {c[0]: c for c in CASES}
iinfo_cases = [(by_pair["foo=1"], ("-v",)), (by_pair["gain=1.5"], ("-v",)),
               (by_pair["window=0,0,0,1"], ()), (by_pair["seed="], ())]
results = e2e.run_many([[e2e.IINFO] + list(args) + [bad_name(c[0])]
                        for c, args in iinfo_cases])
for ((pair, key, value, texts), args), r in zip(iinfo_cases, results):
    label = "iinfo %s" % " ".join(list(args) + [bad_name(pair)])
    t.check("%s exits non-zero" % label, r.rc != 0, r)
    check_message(label, r, key, value, texts)
    t.check("%s prints no channel list" % label,
            "channel list" not in r.out, r.out)

# The Python bindings refuse bad names too (one child process for all).
CHILD = """
import sys
sys.path.insert(0, %r)
import gardner_e2e as e2e
for name in sys.argv[1:]:
    inp = e2e.oiio.ImageInput.open(name)
    print("OPENED" if inp is not None else "REFUSED", name, flush=True)
    if inp is not None:
        inp.close()
""" % os.path.dirname(os.path.abspath(__file__))
names = [bad_name(c[0]) for c in BINDING_CASES]
names.append("gardner:res=64x32:seed3")  # a pair that is not key=value
r = e2e.run([sys.executable, "-B", "-c", CHILD] + names)
t.check("bindings child process ran", r.rc == 0, r)
verdicts = dict(l.split(" ", 1)[::-1] for l in r.out.splitlines()
                if l.startswith(("OPENED ", "REFUSED ")))
lines = message_lines(r.err)
for (pair, key, value, texts), name in zip(BINDING_CASES, names):
    t.check("bindings: ImageInput.open(%s) fails" % name,
            verdicts.get(name) == "REFUSED", "got %r" % verdicts.get(name))
    want = ["key '%s'" % key, "'%s'" % value] + texts
    hits = [l for l in lines if all(w in l for w in want)]
    t.check("bindings %s: a 'gardner: ' line names key %r, value %r and "
            "says %s" % (pair, key, value, texts), len(hits) == 1,
            "stderr:\n" + r.err)
t.check("bindings: ImageInput.open(%s) fails" % names[-1],
        verdicts.get(names[-1]) == "REFUSED")
t.check("seed3: a 'gardner: ' line quotes 'seed3' and asks for key=value",
        any("'seed3'" in l and "key=value" in l for l in lines), r.err)

# The plug-in lives as long as its host: the messages it writes to stderr
# for refused names (report_dropped_error) must not keep every distinct
# one.  Before the bound, 380 distinct 512 KB bad names grew the host by
# 199 MB and wrote 210 MB to stderr; now by under 1 MB, one line of at
# most 1024 characters (and the cut's note) per name.
MEMORY_CHILD = """
import sys
sys.path.insert(0, %r)
import gardner_e2e as e2e
def rss():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096
N, WARM = 200, 20
for i in range(N):
    name = "gardner:seed=" + "9" * (512 * 1024) + str(i)
    assert e2e.oiio.ImageInput.open(name) is None
    e2e.oiio.geterror()
    if i == WARM - 1:
        base = rss()
print("GROWTH", rss() - base, N - WARM, flush=True)
""" % os.path.dirname(os.path.abspath(__file__))
# Under AddressSanitizer freed blocks wait in its quarantine (256 MB), which
# would count as growth: the child runs without it.
asan_options = os.environ.get("ASAN_OPTIONS")
if asan_options is not None:
    os.environ["ASAN_OPTIONS"] = asan_options + ":quarantine_size_mb=0"
r = e2e.run([sys.executable, "-B", "-c", MEMORY_CHILD], timeout=600)
if asan_options is not None:
    os.environ["ASAN_OPTIONS"] = asan_options
growth = [l.split() for l in r.out.splitlines() if l.startswith("GROWTH ")]
t.check("memory child process ran", r.rc == 0 and growth, r.rc)
if growth:
    mb = int(growth[0][1]) / 1e6
    print("NOTE: %s distinct 512 KB bad names grew the process by %.1f MB"
          % (growth[0][2], mb))
    t.check("180 distinct 512 KB bad names grow the host by < 8 MB (they "
            "took 94 MB when every message was kept)", mb < 8, "%.1f MB" % mb)
lines = message_lines(r.err)
t.check("each of the 200 names is reported once", len(lines) == 200,
        "%d lines" % len(lines))
t.check("each reported line has at most 1100 characters",
        lines and max(len(l) for l in lines) <= 1100,
        lines and max(len(l) for l in lines))
t.check("a cut line keeps the key, says how much was cut, and keeps "
        "what is expected",
        lines and all("key 'seed'" in l and "characters ...]" in l
                      and l.endswith("expected a 64-bit integer")
                      for l in lines), lines[:1])

t.finish()
