# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""Shared helpers for the end-to-end tests: the tools, the environment that
makes OpenImageIO find the built plug-in, running a command, reading an image
into numpy, a scratch directory per test and a small check counter.

Each test script does

    t = gardner_e2e.Test("test_name")
    t.check("what", condition, "detail when it fails")
    ...
    t.finish()          # prints "N passed, M failed"; exits 1 on failure

and runs with OIIO_LIBRARY_PATH pointing at the build's plugins/ directory
(CTest sets it; otherwise GARDNER_BUILD_DIR/plugins, otherwise the
build-e2e/ or build/ directory next to this source tree).
"""

import os
import shutil
import subprocess
import sys
import tempfile
import traceback

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.environ.get("GARDNER_SOURCE_DIR",
                            os.path.dirname(os.path.dirname(HERE)))


def _plugin_dir():
    """The directory holding gardner.imageio.so."""
    for d in os.environ.get("OIIO_LIBRARY_PATH", "").split(os.pathsep):
        if d and os.path.isfile(os.path.join(d, "gardner.imageio.so")):
            return d
    candidates = []
    if os.environ.get("GARDNER_BUILD_DIR"):
        candidates.append(os.path.join(os.environ["GARDNER_BUILD_DIR"],
                                       "plugins"))
    for b in ("build-e2e", "build"):
        candidates.append(os.path.join(SOURCE_DIR, b, "plugins"))
    for d in candidates:
        if os.path.isfile(os.path.join(d, "gardner.imageio.so")):
            return d
    return None


PLUGIN_DIR = _plugin_dir()
if PLUGIN_DIR is None:
    print("FATAL: gardner.imageio.so not found (set OIIO_LIBRARY_PATH or "
          "GARDNER_BUILD_DIR)")
    sys.exit(2)
# Set before OpenImageIO is imported, so that the bindings and every child
# process search the build's plugins.
os.environ["OIIO_LIBRARY_PATH"] = PLUGIN_DIR

try:
    import numpy as np  # noqa: E402
    import OpenImageIO as oiio  # noqa: E402
except ImportError:
    print("FATAL: numpy or the OpenImageIO Python bindings are missing; "
          "run with "
          "/usr/bin/python3 (%s was used)" % sys.executable)
    sys.exit(2)
oiio.attribute("plugin_searchpath", PLUGIN_DIR)


def tool(name):
    """The path of an OpenImageIO command-line tool."""
    path = shutil.which(name)
    if path is None:
        print("FATAL: %s is not on PATH" % name)
        sys.exit(2)
    return path


OIIOTOOL = tool("oiiotool")
IINFO = tool("iinfo")
IDIFF = tool("idiff")


class Result:
    def __init__(self, args, rc, out, err):
        self.args, self.rc, self.out, self.err = args, rc, out, err

    def __repr__(self):
        return "rc=%d cmd=%s\n  stdout: %s\n  stderr: %s" % (
            self.rc, " ".join(self.args), self.out.strip()[:2000],
            self.err.strip()[:2000])


def run(args, cwd=None, timeout=120):
    """Run `args` (a list), returning a Result (rc, out, err as text)."""
    p = subprocess.run(args, cwd=cwd, stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, timeout=timeout,
                       env=os.environ.copy())
    return Result(list(args), p.returncode,
                  p.stdout.decode("utf-8", "replace"),
                  p.stderr.decode("utf-8", "replace"))


def run_many(arg_lists, cwd=None, jobs=None):
    """run() each argument list, several at a time (the tools start slowly:
    about 0.3 s of CPU each); the Results in the order given."""
    from concurrent.futures import ThreadPoolExecutor
    jobs = jobs or max(1, min(4, os.cpu_count() or 1))
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        return list(pool.map(lambda a: run(a, cwd=cwd), arg_lists))


def oiiotool(*args, cwd=None):
    return run([OIIOTOOL] + list(args), cwd=cwd)


def iinfo(*args, cwd=None):
    return run([IINFO] + list(args), cwd=cwd)


def idiff(*args, cwd=None):
    return run([IDIFF] + list(args), cwd=cwd)


class Image:
    """Pixels (float32 numpy array, shape (H, W, C)), channel names, spec."""

    def __init__(self, pixels, channels, spec):
        self.pixels, self.channels, self.spec = pixels, channels, spec

    def channel(self, name):
        return self.pixels[:, :, self.channels.index(name)]


def read_image(name):
    """Read a file or a `gardner:` pseudo-file with the Python bindings.

    Returns an Image, or raises RuntimeError with OpenImageIO's message.
    """
    inp = oiio.ImageInput.open(name)
    if inp is None:
        raise RuntimeError("cannot open %r: %s" % (name, oiio.geterror()))
    try:
        spec = inp.spec()
        pixels = inp.read_image("float")
        if pixels is None:
            raise RuntimeError("cannot read %r: %s" % (name, inp.geterror()))
        pixels = np.asarray(pixels, dtype=np.float32)
        if pixels.ndim == 2:
            pixels = pixels[:, :, np.newaxis]
        # Copy the spec's fields we need: the ImageSpec dies with the input.
        info = {
            "width": spec.width,
            "height": spec.height,
            "nchannels": spec.nchannels,
            "format": str(spec.format),
            "attribs": {a.name: a.value for a in spec.extra_attribs},
        }
        return Image(pixels, list(spec.channelnames), info)
    finally:
        inp.close()


def iinfo_attributes(text):
    """`iinfo -v` output as {name: value text} (values unquoted)."""
    attrs = {}
    for line in text.splitlines():
        line = line.strip()
        if ": " not in line:
            continue
        k, v = line.split(": ", 1)
        v = v.strip()
        if len(v) >= 2 and v[0] == '"' and v[-1] == '"':
            v = v[1:-1]
        attrs[k.strip()] = v
    return attrs


def file_bytes(path):
    with open(path, "rb") as f:
        return f.read()


def max_abs(a, b):
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    if a.shape != b.shape:
        return float("inf")
    if a.size == 0:
        return 0.0
    return float(np.max(np.abs(a - b)))


class Test:
    """A scratch directory and a count of passed and failed checks."""

    def __init__(self, name):
        self.name = name
        self.passed = 0
        self.failed = 0
        self.failures = []
        self.dir = tempfile.mkdtemp(prefix="gardner-e2e-%s-" % name)

    def path(self, *parts):
        return os.path.join(self.dir, *parts)

    def check(self, what, ok, detail=""):
        """Record one check; print PASS/FAIL and, on failure, the detail."""
        ok = bool(ok)
        if ok:
            self.passed += 1
            print("PASS: %s" % what)
        else:
            self.failed += 1
            self.failures.append(what)
            print("FAIL: %s" % what)
            if detail:
                for line in str(detail).splitlines():
                    print("      %s" % line)
        sys.stdout.flush()
        return ok

    def check_close(self, what, got, expected, tol):
        """max |got - expected| <= tol, reporting the worst pixel."""
        got = np.asarray(got, dtype=np.float64)
        expected = np.asarray(expected, dtype=np.float64)
        if got.shape != expected.shape:
            return self.check(what, False, "shape %s, expected %s"
                              % (got.shape, expected.shape))
        err = np.abs(got - expected)
        worst = float(np.max(err)) if err.size else 0.0
        ok = worst <= tol
        detail = ""
        if not ok:
            idx = np.unravel_index(int(np.argmax(err)), err.shape)
            detail = ("max abs error %.3g > %.3g at %s: got %.9g, expected "
                      "%.9g; %d of %d values off by more than the tolerance"
                      % (worst, tol, tuple(int(v) for v in idx),
                         got[idx], expected[idx], int(np.sum(err > tol)),
                         err.size))
        return self.check("%s (max abs err %.2g)" % (what, worst), ok,
                          detail)

    def guard(self, what, fn, *args, **kwargs):
        """Run fn; an exception counts as one failed check."""
        try:
            return fn(*args, **kwargs)
        except Exception:
            self.check(what, False, traceback.format_exc())
            return None

    def finish(self):
        shutil.rmtree(self.dir, ignore_errors=True)
        if self.failed:
            print("failed checks:")
            for f in self.failures:
                print("  - %s" % f)
        print("%d passed, %d failed" % (self.passed, self.failed))
        sys.stdout.flush()
        sys.exit(1 if self.failed else 0)
