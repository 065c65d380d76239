# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""End-to-end: a sequence rendered on a real Slurm by tools/gardner-slurm.

The test starts a private single-node cluster in its scratch folder --
munged with its own key and socket, slurmctld and slurmd from a generated
slurm.conf (free ports on 127.0.0.1 only; state, spool, pid and log files in
the folder) with SLURM_CONF pointing at it -- and stops it at the end,
whatever happens, by the daemons' pid files.  Then:

* 4 frames x 4 tiles of a small moving scene, 2 frames a task: every final
  frame equals the whole-frame render of the same frame bit for bit (every
  channel, and the same channel types), the frames differ from each other,
  no part or temporary file is left, `status` counts 4 of 4 done;
* a scene whose keyframed vfov leaves (0, 180) at frame 3 only: frames 1,
  2, 4 are complete, frame 3 is absent; the assembly job's log and `status`
  name it and its file; its task's log has the compositor's error;
* the scene fixed, `--resume` submits only frame 3 (4 tasks) and completes
  it; a second `--resume` submits nothing;
* usage errors exit 2 naming the option;
* no process of the cluster outlives it.

Needs root (the daemons run as SlurmUser=root); otherwise it exits 77.
"""

import ctypes
import os
import re
import signal
import socket
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402

import gardner_e2e as e2e  # noqa: E402
import composite_e2e as ce  # noqa: E402

SLURM_SCRIPT = os.path.join(e2e.SOURCE_DIR, "tools", "gardner-slurm")
WAIT = 120  # seconds a submission may take at most

if os.geteuid() != 0:
    print("SKIP: the private Slurm cluster runs its daemons as root "
          "(SlurmUser=root); run this test as root")
    sys.exit(77)
# slurmd 22.05 initialises its cgroup plugin whatever the ProctrackType and
# TaskPlugin, and stops without a cgroup file system: every booted Linux has
# one; a chroot that bind-mounts /sys without its submounts does not.
if not os.path.ismount("/sys/fs/cgroup"):
    print("SKIP: no cgroup file system is mounted on /sys/fs/cgroup, and "
          "slurmd 22.05 cannot start without one (in a chroot, bind-mount "
          "/sys with its submounts: mount --rbind /sys DIR/sys)")
    sys.exit(77)

t = e2e.Test("slurm_farm")

# Debian 12: munge, slurmctld, slurmd, slurm-client (sbatch, squeue, sinfo).
MUNGED = e2e.tool("munged")
SLURMCTLD = e2e.tool("slurmctld")
SLURMD = e2e.tool("slurmd")
SBATCH = e2e.tool("sbatch")
SQUEUE = e2e.tool("squeue")
SINFO = e2e.tool("sinfo")
SCANCEL = e2e.tool("scancel")

W, H = 96, 54
FPS = 24


def scene(vfov=55):
    """A small moving scene: a plane layer and one ellipsoid, both drifting
    with their wind."""
    return {
        "camera": {"position": [0, -2000, 300], "look_at": [0, 6000, 1800],
                   "vfov": vfov, "resolution": [W, H]},
        "layers": [
            {"name": "sheet", "type": "plane", "altitude": 5000,
             "fx": 0.00015, "fy": 0.0001, "seed": 4, "coverage": 0.4,
             "wind": [3000, 1000, 0]},
            {"name": "puff", "type": "ellipsoids", "fx": 0.0012,
             "fy": 0.0012, "seed": 5, "wind": [4000, 0, 0],
             "ellipsoids": [{"center": [0, 3500, 1500],
                             "radii": [1200, 700, 400]}]},
        ],
    }


# Frame F is at F/24 s: frame 3 at 0.125 s is the only one inside the step
# key [0.1, 0.15) where vfov is 200.
BAD_VFOV = {"keyframes": [[0, 55], [0.1, 200], [0.15, 55]],
            "interpolation": "step"}


def slurm_env():
    """The environment of Slurm's daemons and commands, and so of the jobs
    (sbatch passes it on): this test's, without the sanitizer build's
    LD_PRELOAD of the ASan runtime (Slurm is not ours to instrument) and
    without OIIO_LIBRARY_PATH (oiiotool would then dlopen the instrumented
    plug-in with no runtime loaded first; the scenes here do not use it).
    gardner-composite, instrumented itself, keeps its own ASAN_OPTIONS."""
    env = dict(os.environ)
    env.pop("LD_PRELOAD", None)
    env.pop("OIIO_LIBRARY_PATH", None)
    if env.get("GARDNER_OWN_ASAN_OPTIONS"):
        env["ASAN_OPTIONS"] = env["GARDNER_OWN_ASAN_OPTIONS"]
    return env


def run(args, timeout=60):
    """e2e.run() with slurm_env()."""
    p = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       timeout=timeout, env=slurm_env())
    return e2e.Result(list(args), p.returncode,
                      p.stdout.decode("utf-8", "replace"),
                      p.stderr.decode("utf-8", "replace"))


def die_with_parent():
    """In a daemon's child process before exec: SIGTERM when this test's
    process dies, even by SIGKILL, so no daemon outlives a killed test
    (prctl PR_SET_PDEATHSIG)."""
    libc = ctypes.CDLL(None, use_errno=True)
    libc.prctl(1, signal.SIGTERM, 0, 0, 0)


def hostname_resolves():
    try:
        socket.getaddrinfo(socket.gethostname(), None)
        return True
    except OSError:
        return False


# Slurm binds its daemons to this machine's own address when told not to
# bind to any (NoCtldInAddrAny, NoInAddrAny), and finds that address by
# looking up the hostname.  A minimal Debian (mmdebstrap's minbase) has no
# /etc/hosts, so there the lookup fails and the daemons bind to any address
# instead (on random ports, munge-authenticated, for the test's length).
LOOPBACK_ONLY = hostname_resolves()
BIND_LINE = ("# Bind to this host's own address (127.0.0.1 here), not any.\n"
             "CommunicationParameters=NoCtldInAddrAny,NoInAddrAny"
             if LOOPBACK_ONLY else
             "# The hostname does not resolve (no /etc/hosts): bind to any.")


def free_port():
    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


class Cluster:
    """munged, slurmctld and slurmd of a private single-node cluster whose
    every file is under `folder`."""

    def __init__(self, folder):
        self.dir = folder
        self.procs = []
        self.pid_files = []
        self.conf = None
        self.ports = []

    def path(self, *parts):
        return os.path.join(self.dir, *parts)

    def node_line(self):
        """`slurmd -C`'s description of this machine, as node localhost."""
        r = run([SLURMD, "-C"])
        line = r.out.splitlines()[0] if r.rc == 0 and r.out else ""
        keys = dict(re.findall(r"(\w+)=(\S+)", line))
        cpus = keys.get("CPUs", str(os.cpu_count() or 1))
        words = ["NodeName=localhost", "NodeAddr=127.0.0.1",
                 "CPUs=" + cpus]
        for k in ("Boards", "SocketsPerBoard", "CoresPerSocket",
                  "ThreadsPerCore", "RealMemory"):
            if k in keys:
                words.append("%s=%s" % (k, keys[k]))
        return " ".join(words + ["State=UNKNOWN"])

    def start(self):
        for d in ("munge", "state", "spool", "log"):
            os.makedirs(self.path(d), mode=0o700)
        key = self.path("munge", "munge.key")
        with open(key, "wb") as f:
            f.write(os.urandom(1024))
        os.chmod(key, 0o400)
        self.socket = self.path("munge", "munge.socket")
        self.conf = self.path("slurm.conf")
        ctld_port, d_port = free_port(), free_port()
        while d_port == ctld_port:
            d_port = free_port()
        self.ports = [ctld_port, d_port]
        conf = """\
ClusterName=gardnertest
# The address is given, not looked up: a minimal system may have no
# /etc/hosts, and then "localhost" does not resolve.
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort={ctld_port}
SlurmdPort={d_port}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket={socket}
{bind}
StateSaveLocation={dir}/state
SlurmdSpoolDir={dir}/spool
SlurmctldPidFile={dir}/slurmctld.pid
SlurmdPidFile={dir}/slurmd.pid
SlurmctldLogFile={dir}/log/slurmctld.log
SlurmdLogFile={dir}/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerParameters=batch_sched_delay=0,sched_min_interval=100000
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
MailProg=/bin/true
{node}
PartitionName=render Nodes=localhost Default=YES MaxTime=INFINITE State=UP
""".format(ctld_port=ctld_port, d_port=d_port, socket=self.socket,
           bind=BIND_LINE,
           dir=self.dir, node=self.node_line())
        with open(self.conf, "w") as f:
            f.write(conf)
        os.environ["SLURM_CONF"] = self.conf

        munge_pid = self.path("munge", "munged.pid")
        self.spawn("munged", [MUNGED, "-F", "--force",
                              "--socket=" + self.socket, "--key-file=" + key,
                              "--pid-file=" + munge_pid,
                              "--log-file=" + self.path("munge",
                                                        "munged.log"),
                              "--seed-file=" + self.path("munge",
                                                         "munged.seed")],
                   munge_pid)
        self.wait_for(lambda: os.path.exists(self.socket), "munged's socket")
        self.spawn("slurmctld", [SLURMCTLD, "-D", "-i"],
                   self.path("slurmctld.pid"))
        self.spawn("slurmd", [SLURMD, "-D", "-N", "localhost"],
                   self.path("slurmd.pid"))
        self.wait_for(lambda: "idle" in run(
            [SINFO, "-h", "-o", "%T"], timeout=10).out, "node localhost idle")

    def spawn(self, name, args, pid_file):
        log = open(self.path("log", name + ".out"), "w")
        p = subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT,
                             stdin=subprocess.DEVNULL, env=slurm_env(),
                             preexec_fn=die_with_parent)
        log.close()
        self.procs.append((name, p))
        self.pid_files.append(pid_file)

    def wait_for(self, ready, what, limit=30):
        end = time.time() + limit
        while time.time() < end:
            for name, p in self.procs:
                if p.poll() is not None:
                    raise RuntimeError("%s exited (%d) while waiting for %s:"
                                       "\n%s" % (name, p.returncode, what,
                                                 self.logs()))
            if ready():
                return
            time.sleep(0.2)
        raise RuntimeError("no %s after %d s:\n%s" % (what, limit,
                                                      self.logs()))

    def logs(self):
        text = []
        for name in sorted(os.listdir(self.path("log"))):
            with open(self.path("log", name), errors="replace") as f:
                text.append("--- %s\n%s" % (name, f.read()[-3000:]))
        return "\n".join(text)

    def stop(self):
        """Cancel every job, then stop the daemons by their pid files
        (slurmd, slurmctld, munged), waiting for each."""
        if self.procs and self.conf:
            try:
                run([SCANCEL, "--full", "--user=root"], timeout=20)
            except subprocess.TimeoutExpired:
                pass  # a controller that never came up: stop the daemons
        for pid_file, (name, p) in reversed(list(zip(self.pid_files,
                                                     self.procs))):
            pid = None
            try:
                with open(pid_file) as f:
                    pid = int(f.read().split()[0])
            except (OSError, ValueError, IndexError):
                pass
            if pid != p.pid:  # no pid file yet: the process we started
                pid = p.pid
            if p.poll() is None:
                os.kill(pid, signal.SIGTERM)
                try:
                    p.wait(timeout=15)
                except subprocess.TimeoutExpired:
                    os.kill(pid, signal.SIGKILL)
                    p.wait(timeout=15)
        self.procs = []


def listening(ports):
    """{port: the local addresses listening on it} for `ports`, from the
    kernel's TCP tables (state 0A is LISTEN)."""
    found = {}
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            lines = open(table).read().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            local, state = line.split()[1], line.split()[3]
            addr, port = local.split(":")
            if state != "0A" or int(port, 16) not in ports:
                continue
            if len(addr) == 8:
                text = socket.inet_ntop(socket.AF_INET,
                                        bytes.fromhex(addr)[::-1])
            else:
                raw = bytes.fromhex(addr)
                text = socket.inet_ntop(socket.AF_INET6, b"".join(
                    raw[k:k + 4][::-1] for k in range(0, 16, 4)))
            found.setdefault(int(port, 16), set()).add(text)
    return found


def gardner_slurm(*args):
    """Run gardner-slurm; `submit` is given this build's compositor."""
    args = [str(a) for a in args]
    if args[:1] == ["submit"]:
        args[1:1] = ["--composite", ce.COMPOSITE]
    return run([SLURM_SCRIPT] + args, timeout=60)


def job_ids(r):
    m = re.search(r"render job (\d+): (\d+) tasks", r.out)
    a = re.search(r"assembly job (\d+), after job", r.out)
    if not m or not a:
        return None
    return m.group(1), a.group(1), int(m.group(2))


def wait_jobs(ids):
    """Until slurmctld has none of `ids` queued or running; True if in
    time."""
    end = time.time() + WAIT
    while time.time() < end:
        r = run([SQUEUE, "-h", "-o", "%F"], timeout=10)
        if r.rc == 0 and not set(r.out.split()) & set(ids):
            return True
        time.sleep(0.3)
    return False


def leftovers(folder):
    """Files other than final frames: parts and temporaries."""
    found = []
    for root, dirs, files in os.walk(folder):
        for f in files:
            p = os.path.join(root, f)
            if f.endswith(".exr") and (root != folder or f.startswith(".")):
                found.append(p)
    return found


def our_processes(marker):
    """Processes (other than this one) whose command line or environment
    names the cluster's folder."""
    found = []
    for pid in filter(str.isdigit, os.listdir("/proc")):
        if int(pid) == os.getpid():
            continue
        try:
            with open("/proc/%s/cmdline" % pid, "rb") as f:
                cmd = f.read()
            with open("/proc/%s/environ" % pid, "rb") as f:
                env = f.read()
            with open("/proc/%s/stat" % pid) as f:
                state = f.read().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if state != "Z" and (marker in cmd or marker in env):
            found.append("%s: %s" % (pid, cmd.replace(b"\0", b" ")[:200]))
    return found


def same_channels_and_types(a, b):
    """iinfo's channel list (names and types) of two files."""
    def channels(p):
        m = re.search(r"channel list: (.*)", e2e.iinfo("-v", p).out)
        return m.group(1) if m else None
    return channels(a), channels(b)


# ---- usage errors (no cluster needed) ---------------------------------------

good = ce.write_scene(t, "good.json", scene())
for args, what, message in (
        (["--frames", "1-4", "--tiles", "4", "-o", t.path("x.#.png")],
         "a PNG with --tiles 4",
         "-o %s: tiles are assembled as OpenEXR" % t.path("x.#.png")),
        (["--frames", "4-1", "-o", t.path("x.#.exr")], "frames 4-1",
         "--frames: '4-1' in '4-1': the range ends before it starts"),
        (["--frames", "1-4", "--tiles", "0", "-o", t.path("x.#.exr")],
         "--tiles 0", "--tiles: '0'; expected a whole number >= 1"),
        (["--frames", "1-4", "-o", t.path("x.exr")], "no frame wildcard",
         "several frames need a frame-number wildcard"),
        (["--frames", "1-4", "-o", t.path("x.#.exr"), "--", "--tile", "1/2"],
         "--tile after --", "'--tile' after --: gardner-slurm sets it")):
    r = gardner_slurm("submit", good, *args)
    t.check("%s: exit 2, the message names it" % what,
            r.rc == 2 and message in r.err, r)
t.check("no part folder was made by a refused submission",
        not os.path.exists(t.path(".gardner-slurm")))

# ---- the whole-frame reference ----------------------------------------------

os.makedirs(t.path("ref"))
r = ce.composite(good, "-q", "--fps", FPS, "--frames", "1-4", "-o",
                 t.path("ref", "clouds.#.exr"))
t.check("the reference frames 1-4 render", r.rc == 0, r)
ref = {f: t.guard("read reference frame %d" % f, e2e.read_image,
                  t.path("ref", "clouds.%04d.exr" % f)) for f in range(1, 5)}
if all(ref.values()):
    t.check("the scene moves: each frame differs from the one before",
            all(not np.array_equal(ref[f].pixels, ref[f + 1].pixels)
                for f in range(1, 4)))


def check_frames(folder, frames, what):
    for f in frames:
        final = os.path.join(folder, "clouds.%04d.exr" % f)
        img = t.guard("%s: read frame %d" % (what, f), e2e.read_image, final)
        if img is None or ref[f] is None:
            continue
        t.check("%s: frame %d equals the whole-frame render bit for bit, "
                "every channel" % (what, f),
                img.channels == ref[f].channels
                and img.pixels.shape == ref[f].pixels.shape
                and np.array_equal(img.pixels, ref[f].pixels),
                "channels %s vs %s" % (img.channels, ref[f].channels))
        got, want = same_channels_and_types(final, t.path(
            "ref", "clouds.%04d.exr" % f))
        t.check("%s: frame %d keeps the channel types (%s)" % (what, f, want),
                got is not None and got == want, "%s vs %s" % (got, want))


def start_cluster():
    """Start a private cluster; a start that fails (a free port taken by
    another test between choosing and binding it, a daemon that exits) is
    stopped, reported with its logs, and tried again in a new folder with
    new ports, three times at most."""
    global cluster
    for attempt in range(1, 4):
        cluster = Cluster(t.path("cluster-%d" % attempt))
        try:
            cluster.start()
            return
        except Exception as e:  # noqa: BLE001 (reported, then retried)
            print("cluster start, attempt %d: %s" % (attempt, e))
            cluster.stop()
            if attempt == 3:
                raise


cluster = Cluster(t.path("cluster-0"))
started = time.time()
# CTest's timeout sends SIGTERM: stop the cluster in `finally` then too.
signal.signal(signal.SIGTERM, lambda sig, frame: sys.exit(1))
try:
    t.guard("the private cluster starts", start_cluster)
    where = listening(cluster.ports)
    bound = {"127.0.0.1"} if LOOPBACK_ONLY else {"0.0.0.0"}
    t.check("slurmctld and slurmd listen on their ports %s at %s only"
            % (cluster.ports, ", ".join(bound)), sorted(where) == sorted(
                cluster.ports) and all(v == bound for v in where.values()),
            where)
    print("cluster up in %.1f s" % (time.time() - started))

    # ---- 4 frames x 4 tiles, 2 frames a task --------------------------------
    outa = t.path("a")
    r = gardner_slurm("submit", good, "-o", os.path.join(outa, "clouds.#.exr"),
                      "--frames", "1-4", "--tiles", "4", "--chunk", "2",
                      "--fps", FPS, "--time", "5", "--mem", "500M")
    ids = job_ids(r)
    t.check("submit prints the render job (8 tasks) and the assembly job",
            r.rc == 0 and ids is not None and ids[2] == 8, r)
    if ids:
        t0 = time.time()
        t.check("the jobs finish within %d s" % WAIT, wait_jobs(ids[:2]),
                cluster.logs())
        print("4 frames x 4 tiles in %.1f s" % (time.time() - t0))
        check_frames(outa, range(1, 5), "4x4 tiles")
        t.check("only the four final frames are left (no part, no "
                "temporary)", not leftovers(outa)
                and sorted(f for f in os.listdir(outa) if f.endswith(".exr"))
                == ["clouds.%04d.exr" % f for f in range(1, 5)],
                leftovers(outa))
        s = gardner_slurm("status", ids[1])
        t.check("status: frames done: 4 of 4, every frame assembled",
                s.rc == 0 and "frames done: 4 of 4" in s.out
                and "assembled: every frame" in s.out, s)

    # ---- a task that fails: frame 3's scene is out of range -----------------
    outb = t.path("b")
    bad_scene = scene(vfov=BAD_VFOV)
    bad = ce.write_scene(t, "shot.json", bad_scene)
    submit_b = ["submit", bad, "-o", os.path.join(outb, "clouds.#.exr"),
                "--frames", "1-4", "--tiles", "4", "--fps", FPS]
    r = gardner_slurm(*submit_b)
    ids = job_ids(r)
    t.check("submit with a bad frame 3: 16 tasks", r.rc == 0 and ids
            and ids[2] == 16, r)
    if ids:
        r = gardner_slurm(*submit_b, "--resume")
        t.check("--resume while that submission is queued: exit 1 naming "
                "its jobs", r.rc == 1 and "--resume: job(s) %s, %s of " % (
                    ids[0], ids[1]) in r.err
                and "are still queued or running" in r.err, r)
        t.check("the jobs finish within %d s" % WAIT, wait_jobs(ids[:2]),
                cluster.logs())
        check_frames(outb, (1, 2, 4), "frame 3 failing")
        final3 = os.path.join(outb, "clouds.0003.exr")
        t.check("frame 3 has no final file", not os.path.exists(final3))
        t.check("no part or temporary file is left", not leftovers(outb),
                leftovers(outb))
        logs = os.path.join(outb, ".gardner-slurm", "clouds._.exr", "logs")
        alog = os.path.join(logs, "assemble-%s.log" % ids[1])
        text = open(alog).read() if os.path.isfile(alog) else ""
        t.check("the assembly job's log names the missing frame and its "
                "file", "assembled 3 of 4 frames" in text
                and "missing frames: 3\n" in text
                and "frame 3 missing (%s)" % final3 in text, text)
        # Frame 3 is chunk 2 (0-based) of 4 tiles: tasks 8..11.
        tlog = os.path.join(logs, "render-%s_8.log" % ids[0])
        text = open(tlog).read() if os.path.isfile(tlog) else ""
        t.check("frame 3's task log has the compositor's error",
                "at frame 3: camera.vfov: " in text
                and "is out of range; expected a number of degrees in (0, 180)"
                in text, text)
        s = gardner_slurm("status", ids[0])
        t.check("status: 3 of 4 done, frame 3 missing, by name",
                s.rc == 0 and "frames done: 3 of 4" in s.out
                and "missing frames: 3\n" in s.out
                and "frame 3 (%s)" % final3 in s.out, s)

        # ---- fixed, --resume renders only frame 3 ---------------------------
        ce.write_scene(t, "shot.json", scene())
        r = gardner_slurm(*submit_b, "--resume")
        ids = job_ids(r)
        t.check("--resume submits frame 3 only: 4 tasks (1 frames x 4 "
                "tiles)", r.rc == 0 and ids and ids[2] == 4
                and "(1 frames x 4 tiles" in r.out, r)
        if ids:
            t.check("the jobs finish within %d s" % WAIT, wait_jobs(ids[:2]),
                    cluster.logs())
            check_frames(outb, (1, 2, 3, 4), "after --resume")
            t.check("no part or temporary file is left", not leftovers(outb),
                    leftovers(outb))
            s = gardner_slurm("status", ids[1])
            t.check("status of the resumed job: 1 of 1 done",
                    s.rc == 0 and "frames done: 1 of 1" in s.out, s)
        r = gardner_slurm(*submit_b, "--resume")
        t.check("a second --resume has nothing to submit",
                r.rc == 0 and "all 4 frames of" in r.out
                and "nothing to submit" in r.out, r)
finally:
    t.guard("the cluster stops", cluster.stop)
    marker = cluster.dir.encode()
    left = []
    for _ in range(50):
        left = our_processes(marker)
        if not left:
            break
        time.sleep(0.1)
    t.check("no process of the cluster outlives the test", not left,
            "\n".join(left))
    print("cluster session %.1f s" % (time.time() - started))

t.finish()
