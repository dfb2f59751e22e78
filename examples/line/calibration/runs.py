"""Exact runs of the two hosts, batched and kept on disk.

A run is (host, case arguments, wake parameters); its result is the host's summary row as
a dict of floats.  Every run writes its own file under DIR/runs, named by a hash of its
arguments, so that an interrupted demo resumes where it stopped and a point that two
stages share runs once.  The line host's runs go through `line --batch` (over OpenMP
threads) or `mpirun -n NP line-mpi --batch`; the riser's (examples/riser, one process a
run) NP at a time.
"""

import concurrent.futures
import csv
import hashlib
import os
import subprocess


class RunError(RuntimeError):
    pass


def _read_row(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        raise RunError(f"{path}: no result row")
    return {k: float(v) for k, v in zip(rows[0], rows[1])}


def _read_columns(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return {k: [float(r[i]) for r in rows[1:]] for i, k in enumerate(rows[0])}


def _fmt(v):
    if isinstance(v, str):
        return v
    if float(v) == int(v) and abs(v) < 1e15:
        return str(int(v))
    return repr(float(v))


class Runner:
    """The exact runs.  bindir holds line, line-mpi and riser; np > 0 runs the line host
    under mpirun with np ranks, and the riser np at a time (default 2)."""

    def __init__(self, bindir, outdir, np=0):
        self.bindir = bindir
        self.dir = os.path.join(outdir, "runs")
        os.makedirs(self.dir, exist_ok=True)
        self.np = np
        self.count = {"line": 0, "riser": 0}   # runs made (not found on disk)
        self.retried = 0
        self.used = []  # (host, path) of every run asked for, in order (cost())

    def _path(self, host, args):
        h = hashlib.sha1("\t".join([host] + args).encode()).hexdigest()[:16]
        return os.path.join(self.dir, f"{host}_{h}.csv")

    def line(self, jobs, profile=False):
        """jobs: (case_path, {key: value}) pairs, the values the case file's keys (line.md),
        dt among them: the summary of each run, in order (with profile: (summary, the
        profile's columns as a dict of arrays) pairs)."""
        args = []
        for case, sets in jobs:
            a = [case]
            for k in sorted(sets):
                a += ["--set", f"{k}={_fmt(sets[k])}"]
            args.append(a)
        paths = [self._path("line" + ("p" if profile else ""), a) for a in args]
        todo = sorted({p: a for p, a in zip(paths, args) if not os.path.exists(p)}.items())
        if todo:
            tasks = os.path.join(self.dir, "tasks.tsv")
            with open(tasks, "w") as f:
                for p, a in todo:
                    extra = ["--profile", p + ".profile"] if profile else []
                    f.write("\t".join(a + extra + ["--run-info", p + ".info", "-o", p]) + "\n")
            if self.np > 0 and os.access(os.path.join(self.bindir, "line-mpi"), os.X_OK):
                env = dict(os.environ)
                if os.geteuid() == 0:
                    env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
                cmd = ["mpirun", "--oversubscribe", "-n", str(self.np),
                       os.path.join(self.bindir, "line-mpi"), "--batch", tasks]
            else:
                env, cmd = None, [os.path.join(self.bindir, "line"), "--batch", tasks]
            r = subprocess.run(cmd, env=env, capture_output=True, text=True)
            self.count["line"] += len(todo)
            failed = [(p, a) for p, a in todo if not os.path.exists(p)]
            if failed:
                self._retry(failed, r.stderr or r.stdout, profile)
        self.used += [("line", p) for p in paths]
        if profile:
            return [(_read_row(p), _read_columns(p + ".profile")) for p in paths]
        return [_read_row(p) for p in paths]

    def _retry(self, failed, why, profile):
        """A run whose Newton iterations failed is repeated once at half the step (a corner
        of a box can need it); self.retried counts them."""
        for p, a in failed:
            j = next(j for j, x in enumerate(a) if x.startswith("dt=") and a[j - 1] == "--set")
            b = a[:j] + [f"dt={float(a[j][3:]) / 2!r}"] + a[j + 1:]
            extra = ["--profile", p + ".profile"] if profile else []
            r = subprocess.run([os.path.join(self.bindir, "line")] + b + extra +
                               ["--run-info", p + ".info", "-o", p],
                               capture_output=True, text=True)
            self.retried += 1
            if r.returncode != 0:
                raise RunError(f"line {' '.join(a)} failed, and at half the step: "
                               f"{r.stderr.strip()[-300:]} (the batch: {why.strip()[-300:]})")

    def riser(self, jobs):
        """jobs: ({option: value}, {parameter: value}) pairs, riser's options without the
        dashes (current, top-tension, elements, ...) and wake parameters (--set)."""
        args = []
        for opts, sets in jobs:
            a = []
            for k in sorted(opts):
                a += [f"--{k}", _fmt(opts[k])]
            for k in sorted(sets):
                a += ["--set", f"{k}={_fmt(sets[k])}"]
            args.append(a)
        paths = [self._path("riser", a) for a in args]
        todo = sorted({p: a for p, a in zip(paths, args) if not os.path.exists(p)}.items())

        def one(item):
            p, a = item
            tmp = p + ".tmp"
            with open(tmp, "w") as fo, open(p + ".err", "w") as fe:
                child = subprocess.Popen([os.path.join(self.bindir, "riser")] + a,
                                         stdout=fo, stderr=fe)
                _, status, use = os.wait4(child.pid, 0)  # the run's own CPU time
                child.returncode = os.waitstatus_to_exitcode(status)
            if child.returncode != 0:
                with open(p + ".err") as fe:
                    raise RunError(f"riser {' '.join(a)}: {fe.read().strip()[-400:]}")
            with open(p + ".info", "w") as f:
                f.write(f"cpu_total_s\n{use.ru_utime + use.ru_stime!r}\n")
            os.replace(tmp, p)

        if todo:
            with concurrent.futures.ThreadPoolExecutor(max(self.np, 2)) as pool:
                list(pool.map(one, todo))
            self.count["riser"] += len(todo)
        self.used += [("riser", p) for p in paths]
        return [_read_row(p) for p in paths]

    def cost(self, since=0):
        """(distinct runs, their CPU seconds) per host over self.used[since:], each run's
        own cost whether it ran now or was found on disk."""
        out = {"line": [0, 0.0], "riser": [0, 0.0]}
        for host, p in dict.fromkeys(self.used[since:]):
            out[host][0] += 1
            out[host][1] += _read_row(p + ".info")["cpu_total_s"]
        return out
