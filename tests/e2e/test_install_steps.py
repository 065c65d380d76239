# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""Every package that a test, tool or build step uses is installed by a step
of the project: tools/quickstart.sh (its `packages` list) or, for CI-only
tools, .ci/run (its `ci_packages` list).

A green CI on a machine where someone installed a package by hand proves
nothing: on a new Debian 12 machine the README's test command then fails.
So this test lists

* every Python module imported by tests/ and tools/ (standard-library
  modules and the project's own files are exempt),
* every program the tests, tools and scripts run: names passed to
  `tool()`/`shutil.which()`, the first word of argument lists, the commands
  of the shell scripts (.ci/run, tools/*.sh, the README's runnable blocks),

finds the Debian package that provides each (`dpkg -S`), and fails naming
any package that no install step brings, directly or as a dependency of a
package it names.  Packages of the base system (Essential, or Priority
required: what `mmdebstrap --variant=minbase` installs) are exempt.
"""

import ast
import os
import re
import shutil
import subprocess
import sys

import gardner_e2e

t = gardner_e2e.Test("test_install_steps")
SRC = gardner_e2e.SOURCE_DIR
PYTHON = "/usr/bin/python3"

# Shell words that are not programs on PATH (keywords and builtins).
SHELL_WORDS = set("""
if then else elif fi for while until do done case esac in function return
local export set unset shift exit echo printf read cd pwd test [ [[ ]] true
false trap wait eval exec source . command type declare readonly let kill
break continue getopts hash umask ulimit alias
""".split())
# Programs a script calls only on a path that a new machine does not take:
# sudo is used only when the quickstart does not run as root.
NOT_REQUIRED = {"sudo": "used only when not root"}
# Modules built into a program's own Python, not importable by Debian's:
# their import is a use of the program (tools/gardner-povray/cycles.py runs
# inside blender).
EMBEDDED = {"bpy": "blender", "mathutils": "blender"}
# Programs are looked up where a new Debian machine has them, not on this
# session's PATH (which may put other installations first).
SYSTEM_PATH = "/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin"


def repo_files():
    """The files of the checkout, as git knows them (tracked and untracked,
    not ignored)."""
    r = subprocess.run(["git", "-C", SRC, "ls-files", "--cached", "--others",
                        "--exclude-standard"], capture_output=True, text=True)
    if r.returncode != 0:
        t.check("git ls-files works in the source tree", False, r.stderr)
        t.finish()
    return [f for f in r.stdout.splitlines()
            if os.path.isfile(os.path.join(SRC, f))]


def array_in_script(path, name):
    """The words of a bash array `name=( ... )` in a script."""
    text = open(os.path.join(SRC, path)).read()
    m = re.search(r"^\s*%s=\(([^)]*)\)" % re.escape(name), text, re.M)
    if not m:
        return None
    words = []
    for line in m.group(1).splitlines():
        words += line.split("#", 1)[0].split()
    return words


# ---- what the install steps bring ------------------------------------------

named = {}
for script, array in (("tools/quickstart.sh", "packages"),
                      (".ci/run", "ci_packages")):
    words = array_in_script(script, array)
    t.check("%s has a `%s=(...)` list" % (script, array), words is not None)
    for w in words or []:
        named[w] = script


def dpkg_query(fmt, packages):
    r = subprocess.run(["dpkg-query", "-W", "-f", fmt] + list(packages),
                       capture_output=True, text=True)
    return r.stdout


def installed_closure(roots):
    """The installed packages that `roots` bring: the packages themselves and,
    recursively, every installed Depends/Pre-Depends alternative."""
    seen, todo = set(), list(roots)
    while todo:
        batch = [p for p in set(todo) if p not in seen]
        todo = []
        if not batch:
            break
        seen.update(batch)
        out = dpkg_query("${Package}\t${Status}\t${Depends}, ${Pre-Depends}\n",
                         batch)
        for line in out.splitlines():
            parts = line.split("\t")
            if len(parts) < 3 or "install ok installed" not in parts[1]:
                continue
            for dep in parts[2].split(","):
                for alt in dep.split("|"):
                    name = alt.strip().split(" ")[0].split(":")[0]
                    if name and name not in seen:
                        todo.append(name)
    return seen


brought = installed_closure(named)
# Virtual packages resolve through what provides them.
provides = {}
for line in dpkg_query("${Package}\t${Provides}\n", []).splitlines():
    pkg, _, prov = line.partition("\t")
    for p in prov.split(","):
        p = p.strip().split(" ")[0]
        if p:
            provides.setdefault(p, set()).add(pkg)
for virt, pkgs in provides.items():
    if virt in brought:
        brought |= installed_closure(pkgs)

base = set()
for line in dpkg_query("${Package}\t${Priority}\t${Essential}\n",
                       []).splitlines():
    pkg, prio, essential = (line.split("\t") + ["", ""])[:3]
    if prio == "required" or essential == "yes":
        base.add(pkg)


def package_of(path):
    """The package that owns `path` (tried as given, resolved, and in both
    halves of Debian's merged /usr), or None."""
    tries = [path, os.path.realpath(path)]
    for p in list(tries):
        if p.startswith("/usr/"):
            tries.append(p[4:])
        else:
            tries.append("/usr" + p)
    for p in tries:
        r = subprocess.run(["dpkg", "-S", p], capture_output=True, text=True)
        if r.returncode == 0:
            line = r.stdout.splitlines()[0]
            if not line.startswith("diversion"):
                return line.split(":")[0].split(",")[0].strip()
    return None


# ---- what the project uses ---------------------------------------------------

files = repo_files()
def shebang(f):
    with open(os.path.join(SRC, f), "rb") as fh:
        return fh.readline(80)


# Python: *.py, and scripts whose first line names a Python.
py_files = [f for f in files if f.split("/")[0] in ("tests", "tools")
            and (f.endswith(".py") or (b"python" in shebang(f)
                                       and shebang(f).startswith(b"#!")))]
own_modules = {os.path.splitext(os.path.basename(f))[0] for f in files
               if f.endswith(".py")}

# The project's own programs: what CMake builds, and the tools' scripts.
own_programs = set()
for f in files:
    if os.path.basename(f) == "CMakeLists.txt":
        own_programs.update(re.findall(r"add_executable\(\s*([\w.+-]+)",
                                       open(os.path.join(SRC, f)).read()))
    elif f.startswith("tools/") and os.access(os.path.join(SRC, f), os.X_OK):
        own_programs.add(os.path.basename(f))

modules = {}   # module -> first file importing it
programs = {}  # program -> first file running it (a list: strict or not)
strict_programs = set()  # named by tool()/which(): must exist


def note_program(word, where, strict=False):
    if not re.fullmatch(r"(/usr)?(/s?bin/)?[A-Za-z0-9][A-Za-z0-9_.+-]*",
                        word or ""):
        return
    if word in SHELL_WORDS:
        return
    programs.setdefault(word, where)
    if strict:
        strict_programs.add(word)


for f in py_files:
    path = os.path.join(SRC, f)
    try:
        tree = ast.parse(open(path, encoding="utf-8").read(), f)
    except SyntaxError as e:
        t.check("%s parses" % f, False, str(e))
        continue
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0:
            names = [node.module]
        else:
            names = []
        for name in names:
            top = name.split(".")[0]
            if top in EMBEDDED:
                note_program(EMBEDDED[top], f)
            else:
                modules.setdefault(top, f)
        if isinstance(node, ast.Call):
            fn = node.func
            fname = fn.attr if isinstance(fn, ast.Attribute) else getattr(
                fn, "id", "")
            arg = node.args[0] if node.args else None
            if (fname in ("tool", "which") and isinstance(arg, ast.Constant)
                    and isinstance(arg.value, str)):
                note_program(arg.value, f, strict=True)
            elif re.search(r"run|call|popen|check_output|exec", fname, re.I):
                # run(["prog", ...]) or run("prog ...", shell=True)
                if isinstance(arg, (ast.List, ast.Tuple)) and arg.elts:
                    arg = arg.elts[0]
                if isinstance(arg, ast.Constant) and isinstance(arg.value,
                                                                str):
                    words = arg.value.split()
                    if words:
                        note_program(words[0], f)


def shell_commands(text):
    """First words of the simple commands of a shell text (approximate: it
    only has to find programs, and every word it finds is looked up)."""
    words = []
    # Array bodies (packages=( ... )) are words, not commands.
    text = re.sub(r"^\s*[A-Za-z_][A-Za-z0-9_]*=\([^)]*\)", "", text,
                  flags=re.M)
    for line in text.splitlines():
        line = line.split(" #", 1)[0].strip()
        if line.startswith("#"):
            continue
        for part in re.split(r"\|\||&&|[|;&(){}`]|\$\(", line):
            toks = part.strip().split()
            while toks and re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*=.*",
                                        toks[0]):
                toks = toks[1:]  # VAR=value before a command
            while toks and toks[0] in ("sudo", "exec", "time", "env",
                                       "command", "!"):
                if toks[0] == "sudo":
                    note_program("sudo", None)
                toks = toks[1:]
            if toks:
                words.append(toks[0])
    return words


shell_files = [f for f in files
               if f == ".ci/run" or (f.startswith("tools/")
                                     and (f.endswith(".sh")
                                          or re.match(rb"#!\S*(ba|/)sh\b|"
                                                      rb"#!/usr/bin/env bash",
                                                      shebang(f))))]
for f in shell_files:
    for w in shell_commands(open(os.path.join(SRC, f)).read()):
        note_program(w, f)
readme = open(os.path.join(SRC, "README.md"), encoding="utf-8").read()
for block in re.findall(r"<!-- runnable -->\s*\n```(?:sh|bash)\n(.*?)```",
                        readme, re.S):
    for w in shell_commands(block):
        note_program(w, "README.md")

t.check("the scan finds the project's Python modules (numpy, OpenImageIO)",
        {"numpy", "OpenImageIO"} <= set(modules), sorted(modules))
t.check("the scan finds the programs the tests run (oiiotool, idiff, maketx)",
        {"oiiotool", "idiff", "maketx"} <= set(programs), sorted(programs))

# ---- each use resolved to its package ---------------------------------------

stdlib = set(sys.stdlib_module_names)
uses = {}  # package -> [what uses it]
for mod, where in sorted(modules.items()):
    if mod in stdlib or mod in own_modules or mod == "__future__":
        continue
    r = subprocess.run([PYTHON, "-c",
                        "import %s as m, sys; print(getattr(m, '__file__', "
                        "None) or list(m.__path__)[0])" % mod],
                       capture_output=True, text=True,
                       env=dict(os.environ, PYTHONPATH=os.path.dirname(
                           os.path.join(SRC, where))))
    if r.returncode != 0:
        t.check("Python module '%s' (imported by %s) is importable by %s"
                % (mod, where, PYTHON), False, r.stderr.strip()[-300:])
        continue
    path = r.stdout.strip().splitlines()[-1]
    pkg = package_of(path)
    t.check("Python module '%s' (%s) belongs to a Debian package" % (mod, path),
            pkg is not None, "imported by %s" % where)
    if pkg:
        uses.setdefault(pkg, []).append("module %s (%s)" % (mod, where))

for prog, where in sorted(programs.items()):
    if prog in NOT_REQUIRED or prog in own_programs or where is None:
        continue
    path = prog if prog.startswith("/") else shutil.which(prog,
                                                           path=SYSTEM_PATH)
    if path is None or not os.path.exists(path):
        if prog in strict_programs:
            t.check("program '%s' (run by %s) is on PATH" % (prog, where),
                    False)
        continue
    if os.path.realpath(path).startswith(os.path.realpath(SRC) + os.sep):
        continue  # the project's own
    pkg = package_of(path)
    if pkg is None:
        t.check("program '%s' (%s, run by %s) comes from a Debian package"
                % (prog, path, where), False)
        continue
    uses.setdefault(pkg, []).append("program %s (%s)" % (prog, where))

missing = {pkg: what for pkg, what in uses.items()
           if pkg not in brought and pkg not in base}
t.check("every package the project uses is installed by tools/quickstart.sh "
        "or .ci/run", not missing,
        "; ".join("%s, for %s" % (p, ", ".join(w))
                  for p, w in sorted(missing.items())))
print("checked %d modules and %d programs against %d named packages "
      "(%d with their dependencies)"
      % (len(modules), len(programs), len(named), len(brought)))

# Control: the check can fail.  A package the steps do not bring (here one
# of the base system's would be exempt, so take a used package out of the
# named list) is reported.
without = installed_closure(set(named) - {"python3-matplotlib"})
t.check("control: without python3-matplotlib in the lists, the module "
        "matplotlib is reported", "python3-matplotlib" in uses
        and "python3-matplotlib" not in without,
        "uses: %s" % sorted(uses))
t.finish()
