#!/usr/bin/python3
"""The sweep's MPI and resume test: a tiny sweep (the quick profile's three points, a few hundred steps each) run

  one     in one process (no MPI launcher: no MPI call at all),
  mpi     under `mpirun -np 2` on localhost,
  killed  under `mpirun -np 2`, SIGKILLed (the whole process group) once a job has finished and another has saved a
          training checkpoint, then run again in one process;

and every output of the sweep stage (sweep.h5, sweep.json, selected.json, every job's files) must equal `one`'s: HDF5
datasets and attributes bit for bit, JSON numbers, CSV rows (provenance, wall-clock values and sweep.json's `timing`
aside). The rerun of `killed` must run only the jobs without a finished job.json, leave the finished ones' files
untouched, and resume the interrupted training from its checkpoint. Exit 0 when all of that holds.

usage: sweep_test.py --bin BUILD/bin --config pipeline.yaml --work DIR [--mpirun mpirun]
"""
import argparse, fcntl, glob, json, os, re, shutil, signal, subprocess, sys, time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "kill"))
import kill_test  # noqa: E402  (the run-folder comparison)

SETS = ["--set", "sweep.total_steps=6144", "--set", "sweep.checkpoint_every=1"]
PROFILE = "quick"


def wait_unlocked(sweep_dir, timeout=20):
    locks = glob.glob(os.path.join(sweep_dir, ".stage.lock")) + glob.glob(os.path.join(sweep_dir, "jobs", "*",
                                                                                        ".job.lock"))
    deadline = time.monotonic() + timeout
    for path in locks:
        with open(path, "a") as f:
            while True:
                try:
                    fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
                    fcntl.flock(f, fcntl.LOCK_UN)
                    break
                except BlockingIOError:
                    if time.monotonic() > deadline:
                        raise RuntimeError(f"{path} still held {timeout} s after the kill: a rank outlived mpirun")
                    time.sleep(0.02)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--bin", required=True)
    p.add_argument("--config", required=True)
    p.add_argument("--work", required=True)
    p.add_argument("--mpirun", default="mpirun")
    a = p.parse_args()
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    log = open(os.path.join(a.work, "sweep_test.log"), "w")
    problems = []

    def say(msg):
        print(msg, flush=True)
        log.write(msg + "\n")
        log.flush()

    def runs(folder):
        return os.path.join(a.work, folder, "runs")

    def sweep_cmd(folder, ranks):
        cmd = [os.path.join(a.bin, "exo-sweep"), "--config", a.config, "--profile", PROFILE, "--runs-dir",
               runs(folder)] + SETS
        if ranks == 1:
            return cmd
        mpi = [a.mpirun, "-np", str(ranks), "--oversubscribe"]
        if os.geteuid() == 0:
            mpi.append("--allow-run-as-root")
        return mpi + cmd

    def run(folder, ranks):
        r = subprocess.run(sweep_cmd(folder, ranks), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        log.write(f"--- {folder}, {ranks} rank(s): exit {r.returncode}\n{r.stdout}\n")
        if r.returncode != 0:
            problems.append(f"{folder}: exo-sweep with {ranks} rank(s) exited {r.returncode} (see sweep_test.log)")
        return r.stdout

    # the sweep's inputs, once: the quick profile's stages before it
    base = runs("base")
    for until in ("expert", "tune_patient"):
        r = subprocess.run([os.path.join(a.bin, "exo-pipeline"), "run", "--profile", PROFILE, "--config", a.config,
                            "--runs-dir", base, "--reports-dir", os.path.join(a.work, "reports"), "--until", until],
                           stdout=log, stderr=subprocess.STDOUT)
        if r.returncode != 0:
            say(f"FAIL: the stages before the sweep (until {until}) exited {r.returncode}")
            return 1
    for f in ("one", "mpi", "killed"):
        shutil.copytree(base, runs(f), symlinks=True)

    def sweep_dir(folder):
        return os.path.join(runs(folder), PROFILE, "sweep")

    t0 = time.monotonic()
    out_one = run("one", 1)
    say(f"one process: {time.monotonic() - t0:.1f} s")
    t0 = time.monotonic()
    out_mpi = run("mpi", 2)
    say(f"mpirun -np 2: {time.monotonic() - t0:.1f} s")
    m = re.search(r"rank 1 ran (\d+) jobs", out_mpi)
    if not m or int(m.group(1)) < 1:
        problems.append("mpi: rank 1 ran no job (the farm did not spread the jobs)")
    if problems:
        for x in problems:
            say("FAIL: " + x)
        return 1
    jobs = json.load(open(os.path.join(sweep_dir("one"), "sweep.json")))
    n_jobs = len(jobs["points"]) * len(jobs["seeds"])
    if json.load(open(os.path.join(sweep_dir("mpi"), "sweep.json")))["timing"]["ranks"] != 2:
        problems.append("mpi: sweep.json's timing does not say 2 ranks")

    # killed: SIGKILL once one job is finished and another has a training checkpoint, then resume in one process
    killed_at = None
    for attempt in range(5):
        folder = "killed" if attempt == 0 else f"killed{attempt}"
        if attempt:
            shutil.copytree(base, runs(folder), symlinks=True)
        proc = subprocess.Popen(sweep_cmd(folder, 2), stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        d = sweep_dir(folder)
        while proc.poll() is None:
            done = glob.glob(os.path.join(d, "jobs", "*", "job.json"))
            ckpts = [c for c in glob.glob(os.path.join(d, "jobs", "*", "work", "checkpoint.ckpt"))
                     if not os.path.exists(os.path.join(os.path.dirname(os.path.dirname(c)), "job.json"))]
            if done and ckpts:
                os.killpg(proc.pid, signal.SIGKILL)
                killed_at = folder
                break
            time.sleep(0.01)
        proc.wait()
        # wait for the group to empty, as after a real crash
        for _ in range(500):
            try:
                os.killpg(proc.pid, 0)
                time.sleep(0.01)
            except ProcessLookupError:
                break
        if killed_at:
            # the ranks are in process groups of their own and die with mpirun (PR_SET_PDEATHSIG): wait until they
            # have let go of the stage's and the jobs' folder locks, as a user would after a crash
            wait_unlocked(d)
            break
        log.write(f"{folder}: the sweep finished before the kill; again\n")
    if not killed_at:
        say("FAIL: could not kill the sweep mid-way in 5 attempts")
        return 1
    d = sweep_dir(killed_at)
    finished = {j: (os.stat(j).st_mtime_ns, open(j, "rb").read())
                for j in glob.glob(os.path.join(d, "jobs", "*", "job.json"))}
    say(f"killed with {len(finished)} of {n_jobs} jobs finished")
    out = run(killed_at, 1)
    m = re.search(r"(\d+) jobs \(.*\), (\d+) to run", out)
    if not m:
        problems.append("killed: the rerun did not say how many jobs it runs")
    elif int(m.group(2)) != n_jobs - len(finished):
        problems.append(f"killed: the rerun ran {m.group(2)} jobs, expected {n_jobs - len(finished)} "
                        f"(only the unfinished ones)")
    if "resuming at iteration" not in out:
        problems.append("killed: the interrupted job's training did not resume from its checkpoint")
    for j, (mtime, data) in finished.items():
        if os.stat(j).st_mtime_ns != mtime or open(j, "rb").read() != data:
            problems.append(f"killed: the finished job {os.path.relpath(j, d)} was run again")

    for folder in ("mpi", killed_at):
        cmp = kill_test.Compare("")
        cmp.trees(sweep_dir("one"), sweep_dir(folder))
        say(f"{folder} vs one: {cmp.files} files, {cmp.datasets} datasets, {cmp.numbers} JSON numbers, "
            f"{len(cmp.diffs)} differences")
        problems += [f"{folder}: {x}" for x in cmp.diffs[:20]]
        for f in ("sweep.json", "sweep.h5", "selected.json"):
            if not os.path.exists(os.path.join(sweep_dir(folder), f)):
                problems.append(f"{folder}: no {f}")
    for x in problems:
        say("FAIL: " + x)
    if not problems:
        say("sweep test: one process, mpirun -np 2 and a killed-and-resumed run agree")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
