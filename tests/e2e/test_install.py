# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""`cmake --install` makes the plug-in usable with no environment variable
set by hand.

Debian's OpenImageIO 2.4 has no plug-in folder of its own: it searches only
OIIO_LIBRARY_PATH and LD_LIBRARY_PATH.  The install therefore puts the
plug-in in PREFIX/lib/OpenImageIO-plugins and writes the one line that
points OIIO_LIBRARY_PATH there as a profile script, which login shells read:
/etc/profile.d/gardner.sh for the default prefix /usr/local (and /usr),
PREFIX/etc/profile.d/gardner.sh otherwise.

* an install into a scratch prefix: in a clean environment (`env -i`),
  sourcing the installed script is all `iinfo -v gardner:res=64x64` needs;
  sourcing it twice adds the folder once; without it the name is not found;
* the installed gardner-slurm --version prints the project's version;
* docs/python.md and README's Installing, for the scratch prefix P: a
  login shell does not read P/etc/profile.d, so Python finds the plug-in
  only after `. P/etc/profile.d/gardner.sh` or with
  OIIO_LIBRARY_PATH=P/lib/OpenImageIO-plugins;
* the programs and their man pages, the documents (docs/*.md and
  docs/images), the preset files, the example scenes and gardner-povray's
  scenes are installed, each file as the source tree has it; an installed
  preset file reads through the installed plug-in;
* with the default prefix, staged with DESTDIR: the plug-in lands in
  usr/local/lib/OpenImageIO-plugins and the script in etc/profile.d, naming
  /usr/local/lib/OpenImageIO-plugins; and, with the staged tree bound over
  /usr/local and /etc/profile.d in a private mount namespace (root only;
  skipped otherwise), a login shell's Python and iinfo find the plug-in
  with nothing set, a shell that is not a login shell only after
  `. /etc/profile.d/gardner.sh`.
"""

import os
import re
import subprocess

import gardner_e2e

t = gardner_e2e.Test("test_install")
BUILD = os.path.dirname(gardner_e2e.PLUGIN_DIR)
prefix = t.path("prefix")


def cmake_install(*args, env=None):
    r = subprocess.run(["cmake", "--install", BUILD] + list(args),
                       capture_output=True, text=True, env=env)
    t.check("cmake --install %s" % " ".join(args), r.returncode == 0,
            r.stdout[-1500:] + r.stderr[-1500:])


cmake_install("--prefix", prefix)
plugin = os.path.join(prefix, "lib", "OpenImageIO-plugins",
                      "gardner.imageio.so")
script = os.path.join(prefix, "etc", "profile.d", "gardner.sh")
t.check("the plug-in is installed in PREFIX/lib/OpenImageIO-plugins",
        os.path.isfile(plugin))
t.check("the profile script is installed in PREFIX/etc/profile.d",
        os.path.isfile(script))
for prog in ("gardner-composite", "gardner-aa", "gardner-bench",
             "gardner-povray", "gardner-slurm"):
    t.check("%s is installed in PREFIX/bin" % prog,
            os.access(os.path.join(prefix, "bin", prog), os.X_OK))
    page = os.path.join(prefix, "share", "man", "man1", prog + ".1")
    t.check("%s's man page is installed in PREFIX/share/man/man1" % prog,
            os.path.isfile(page) and os.path.getsize(page) > 0)

# The documents, presets and scenes of the source tree, each where the
# install puts it.
SRC = gardner_e2e.SOURCE_DIR
for folder, pattern, dest in (
        ("docs", ".md", "share/doc/gardner"),
        ("docs/images", ".png", "share/doc/gardner/images"),
        ("docs/images/gallery_scenes", ".json",
         "share/doc/gardner/images/gallery_scenes"),
        ("tools/presets", ".gardner", "share/gardner/presets"),
        ("tools/scenes", ".json", "share/gardner/scenes"),
        ("tools/gardner-povray/scenes", ".json",
         "share/gardner/povray/scenes")):
    names = sorted(f for f in os.listdir(os.path.join(SRC, folder))
                   if f.endswith(pattern))
    missing = []
    for f in names:
        got = os.path.join(prefix, dest, f)
        if not os.path.isfile(got) or gardner_e2e.file_bytes(got) != \
                gardner_e2e.file_bytes(os.path.join(SRC, folder, f)):
            missing.append(f)
    t.check("every %s*%s (%s) is installed, the same bytes, in PREFIX/%s"
            % (folder + "/", pattern, ", ".join(names[:3]) + ", ...", dest),
            names and not missing, "missing or different: %s" % missing)

clean = ["env", "-i", "PATH=/usr/bin:/bin", "HOME=" + t.path()]
# LD_PRELOAD etc. of a sanitizer build must survive env -i.
for k in ("LD_PRELOAD", "ASAN_OPTIONS", "LSAN_OPTIONS", "UBSAN_OPTIONS",
          "TSAN_OPTIONS"):
    if k in os.environ:
        clean.append("%s=%s" % (k, os.environ[k]))


def sh(text):
    r = subprocess.run(clean + ["sh", "-c", text], capture_output=True,
                       text=True)
    return r.returncode, r.stdout, r.stderr


rc, out, err = sh(". '%s' && iinfo -v gardner:res=64x64" % script)
t.check("after the profile script, iinfo -v gardner:res=64x64 reads a 64x64 "
        "gardner image", rc == 0 and "64 x   64, 2 channel" in out
        and "channel list: T, TR" in out, out + err)
preset = os.path.join(prefix, "share", "gardner", "presets",
                      "cumulus.gardner")
rc, out, err = sh(". '%s' && iinfo '%s'" % (script, preset))
t.check("the installed preset file PREFIX/share/gardner/presets/"
        "cumulus.gardner reads through the installed plug-in",
        rc == 0 and "cumulus.gardner" in out and "channel" in out, out + err)
rc, out, err = sh(". '%s'; . '%s'; printf %%s \"$OIIO_LIBRARY_PATH\""
                  % (script, script))
t.check("sourced twice, the script adds the plug-in folder once",
        out == os.path.dirname(plugin), repr(out))
rc, out, err = sh("OIIO_LIBRARY_PATH=/somewhere; . '%s'; "
                  "printf %%s \"$OIIO_LIBRARY_PATH\"" % script)
t.check("the script keeps a folder already in OIIO_LIBRARY_PATH",
        out == os.path.dirname(plugin) + ":/somewhere", repr(out))
rc, out, err = sh("iinfo -v gardner:res=64x64")
t.check("control: without the script the name is not found", rc != 0,
        out + err)

# The installed gardner-bench, with nothing set: the plug-in's rows find the
# installed plug-in beside it, the compositor's rows the installed
# bench500.json (docs/benchmarks.md's command sets nothing).
rc, out, err = sh("'%s' --res 16x8 --repeat 1" % os.path.join(
    prefix, "bin", "gardner-bench"))
scene_file = os.path.realpath(os.path.join(prefix, "share", "gardner",
                                           "scenes", "bench500.json"))
t.check("the installed gardner-bench runs its plug-in rows with nothing set",
        rc == 0 and re.search(r"^plugin1 +[0-9.]+ ", out, re.M)
        and "not run" not in out, out + err)
t.check("the installed gardner-bench renders the installed bench500.json",
        "compositor scene " + scene_file in out
        and re.search(r"^composite1 +[0-9.]+ ", out, re.M), out + err)

version = re.search(r"project\(gardner VERSION ([0-9.]+)",
                    open(os.path.join(gardner_e2e.SOURCE_DIR,
                                      "CMakeLists.txt")).read()).group(1)
rc, out, err = sh("'%s' --version" % os.path.join(prefix, "bin",
                                                  "gardner-slurm"))
t.check("the installed gardner-slurm --version prints %s" % version,
        rc == 0 and out == version + "\n", out + err)

# docs/python.md and README's Installing, for another prefix: no shell
# reads PREFIX/etc/profile.d, not even a login shell; sourcing the script
# or setting OIIO_LIBRARY_PATH is what to run.
reader = t.path("read.py")
with open(reader, "w") as f:
    f.write("import OpenImageIO as oiio\n"
            "spec = oiio.ImageBuf('gardner:res=512x256:seed=3').spec()\n"
            "print(spec.width, spec.height, spec.channelnames)\n")
PY = "/usr/bin/python3 '%s'" % reader
PY_OUT = "512 256 ('T', 'TR')\n"
plugins = os.path.dirname(plugin)
rc, out, err = sh('bash -l -c "%s"' % PY)
t.check("--prefix P: a login shell's Python does not find the plug-in by "
        "itself", out != PY_OUT, out + err)
rc, out, err = sh(". '%s' && %s" % (script, PY))
t.check("--prefix P: after '. P/etc/profile.d/gardner.sh' Python reads a "
        "gardner: name", rc == 0 and out == PY_OUT, out + err)
rc, out, err = sh("OIIO_LIBRARY_PATH='%s' %s" % (plugins, PY))
t.check("--prefix P: with OIIO_LIBRARY_PATH=P/lib/OpenImageIO-plugins "
        "Python reads a gardner: name", rc == 0 and out == PY_OUT, out + err)

# The default prefix, staged.
stage = t.path("stage")
cmake_install(env=dict(os.environ, DESTDIR=stage))
staged_plugin = os.path.join(stage, "usr", "local", "lib",
                             "OpenImageIO-plugins", "gardner.imageio.so")
staged_script = os.path.join(stage, "etc", "profile.d", "gardner.sh")
t.check("default prefix: the plug-in goes to "
        "/usr/local/lib/OpenImageIO-plugins", os.path.isfile(staged_plugin))
t.check("default prefix: the script goes to /etc/profile.d",
        os.path.isfile(staged_script))
if os.path.isfile(staged_script):
    text = open(staged_script).read()
    t.check("default prefix: the script points OIIO_LIBRARY_PATH at "
            "/usr/local/lib/OpenImageIO-plugins",
            'OIIO_LIBRARY_PATH="/usr/local/lib/OpenImageIO-plugins' in text,
            text)

# The default prefix as a machine has it, in a private mount namespace
# (nothing outside this test sees it): the staged /usr/local and
# /etc/profile.d bound over the real ones.  A login shell's Python finds
# the plug-in with nothing set; a shell that is not a login shell does not
# until it sources the script.  Needs root (mounts); skipped otherwise.
def in_namespace(command):
    script_text = ("mount --bind '%s' /usr/local && "
                   "mount --bind '%s' /etc/profile.d && %s"
                   % (os.path.join(stage, "usr", "local"),
                      os.path.join(stage, "etc", "profile.d"), command))
    r = subprocess.run(clean + ["unshare", "--mount", "--propagation",
                                "private", "sh", "-c", script_text],
                       capture_output=True, text=True)
    return r.returncode, r.stdout, r.stderr


rc, out, err = in_namespace("true")
if os.geteuid() != 0 or rc != 0:
    print("SKIP: the default prefix in a private mount namespace needs "
          "root and unshare (%s)" % err.strip())
else:
    rc, out, err = in_namespace('bash -l -c "%s"' % PY)
    t.check("default prefix: a login shell's Python reads a gardner: name "
            "with nothing set", rc == 0 and out == PY_OUT, out + err)
    rc, out, err = in_namespace('bash -l -c "iinfo -v gardner:res=64x64"')
    t.check("default prefix: ... and so does its iinfo",
            rc == 0 and "channel list: T, TR" in out, out + err)
    rc, out, err = in_namespace('bash -c "%s"' % PY)
    t.check("default prefix: a shell that is not a login shell does not "
            "find it by itself", out != PY_OUT, out + err)
    rc, out, err = in_namespace(
        'bash -c ". /etc/profile.d/gardner.sh && %s"' % PY)
    t.check("default prefix: ... until it runs '. /etc/profile.d/gardner.sh'",
            rc == 0 and out == PY_OUT, out + err)
t.finish()
