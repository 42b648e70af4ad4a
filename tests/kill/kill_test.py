#!/usr/bin/python3
"""The kill test: the quick profile killed with SIGKILL at seeded random points, then run to the end.

An uninterrupted run (A) is the reference, made from a second clone: a copy of the config and its data/ folder at
another path (the clone/ folder of --work), so that an absolute path leaking into an output differs between A and the
others. Then runs of the config as given into fresh folders B1, B2, ... are started again and again and
each attempt is killed after a random delay: half of the kills hit the whole process group (runner and stage die
at once, as in a power cut), half hit the runner alone (its stage must follow it). After every kill every .h5 file
in the run folder must open. A folder's last attempt runs to the end; then no temp file may remain and every output
must equal A's: HDF5 datasets and attributes bit for bit (provenance and wall-clock fields aside), JSON numbers,
CSV rows (wall-clock columns aside), the report's text (report.md, index.html) with only its named provenance fields
masked, other files byte for byte. Exit 0 when all of that holds over >= --kills kills.

usage: kill_test.py --bin BUILD/bin --config pipeline.yaml --work DIR [--kills 20] [--seed 1] [--profile quick]
"""
import argparse, json, os, random, re, shutil, signal, struct, subprocess, sys, time

import h5py
import numpy as np

# provenance (paths, times, which build) and wall-clock values: the only fields allowed to differ
SKIP_ATTRS = {"stage", "config_hash", "input_hashes", "seed", "git_revision", "program_version", "start_time",
              "end_time", "config_yaml", "executable_hash",
              "ceres_summary"}  # Ceres' report: its timings are wall-clock
# timing: sweep.json's wall-clock section; key: a sweep job's key, which hashes its input files (provenance included)
SKIP_JSON = {"provenance", "wall_s", "elapsed_s", "finished", "timing", "key"}
# the report's text: the provenance fields that differ between runs by design, each replaced by its name. `built`: when
# the report stage ran; `git`: the source revision (git_revision; "+dirty" changes with any edit of the checkout while
# the test runs); in the Provenance section, `input hash`: the hashes of the report's input files, which hold their
# own provenance times (their data is compared file by file), and `finished`: when each stage finished (the Stages
# table, from the run's lock)
REPORT_BUILT = re.compile(r"(built )\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ")
REPORT_GIT = re.compile(r"(git |git revision \| |<td>git revision</td><td>)[0-9a-f]{40}(\+dirty)?")
REPORT_FINISHED = re.compile(r"(finished )\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ")
REPORT_INPUT_HASH = re.compile(r"\b[0-9a-f]{64}\b")
PROVENANCE_HEADINGS = ("\n## Provenance\n", "<h2>Provenance</h2>")
TIMING_CSV = {"time/fps", "time/elapsed_s", "time/sim_s", "time/inference_s", "time/disc_s", "time/ppo_s"}  # rl::is_timing_column


def parse_args():
    p = argparse.ArgumentParser()
    p.add_argument("--bin", required=True)
    p.add_argument("--config", required=True)
    p.add_argument("--work", required=True)
    p.add_argument("--kills", type=int, default=20)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--profile", default="quick")
    p.add_argument("--skip-datasets", default="", help="comma-separated dataset paths (file:path) whose values "
                   "are wall-clock measurements")
    return p.parse_args()


def run_cmd(args, folder, config=None):
    return [os.path.join(args.bin, "exo-pipeline"), "run", "--profile", args.profile, "--config", config or args.config,
            "--runs-dir", os.path.join(folder, "runs"), "--reports-dir", os.path.join(folder, "reports")]


def make_clone(config, dest):
    """A second clone of the config: the file and its folder's data/ (without data/runs/, the generated run folders)
    copied to `dest`; returns the copy's config path."""
    src = os.path.dirname(os.path.abspath(config))
    os.makedirs(dest)
    shutil.copy2(config, dest)
    shutil.copytree(os.path.join(src, "data"), os.path.join(dest, "data"), ignore=shutil.ignore_patterns("runs"))
    return os.path.join(dest, os.path.basename(config))


def snapshot(folder, profile):
    """What an attempt achieved: the stages the lock records as finished, and the training checkpoint's bytes."""
    done = ()
    try:
        done = tuple(sorted(json.load(open(os.path.join(folder, "runs", profile, "pipeline.lock")))["stages"]))
    except (FileNotFoundError, ValueError, KeyError):
        pass
    ckpt = os.path.join(folder, "runs", profile, "train", "policy.ckpt")
    return done, open(ckpt, "rb").read()[-32:] if os.path.exists(ckpt) else b""


def check_h5_open(folder, problems):
    n = 0
    for d, _, files in os.walk(folder):
        for f in files:
            if f.endswith(".h5") and not f.startswith(".tmp-"):
                p = os.path.join(d, f)
                try:
                    with h5py.File(p, "r") as h:
                        h.visit(lambda name: None)
                    n += 1
                except Exception as e:  # noqa: BLE001 - any failure to open is the finding
                    problems.append(f"{p}: does not open after a kill ({e})")
    return n


def read_checkpoint(path):
    """policy.ckpt (io/checkpoint.h): "EXOCKPT1", u64 counts, named arrays of IEEE doubles, named texts, SHA-256."""
    b = open(path, "rb").read()
    if b[:8] != b"EXOCKPT1":
        raise ValueError(f"{path}: not a checkpoint")
    pos = 8

    def u64():
        nonlocal pos
        v = struct.unpack_from("<Q", b, pos)[0]
        pos += 8
        return v

    def text():
        nonlocal pos
        n = u64()
        pos += n
        return b[pos - n:pos]

    arrays, texts = {}, {}
    for _ in range(u64()):
        name = text().decode()
        n = u64()
        arrays[name] = b[pos:pos + 8 * n]
        pos += 8 * n
    for _ in range(u64()):
        name = text().decode()
        texts[name] = text()
    return arrays, texts


# wall-clock entries of a checkpoint: counters = [iteration, steps, gradient steps, episodes, seconds spent]
CKPT_WALL_CLOCK = {"counters": slice(0, 32)}  # the first four counters (4 x 8 bytes) must match; the fifth is time


def mask_report(text, rel, diffs):
    """report.md or index.html with its named provenance fields masked (REPORT_BUILT, REPORT_GIT, REPORT_FINISHED,
    REPORT_INPUT_HASH)."""
    text, n = REPORT_BUILT.subn(r"\1<built>", text)
    text = REPORT_GIT.sub(r"\1<git>", text)
    heading = max(text.find(h) for h in PROVENANCE_HEADINGS)
    if n == 0 or heading < 0:
        diffs.append(f"{rel}: no `built` field or Provenance section to mask (the report's layout changed)")
        return text
    provenance = REPORT_FINISHED.sub(r"\1<finished>", REPORT_INPUT_HASH.sub("<input hash>", text[heading:]))
    return text[:heading] + provenance


def same(x, y):
    """Bit for bit for numbers (NaN equal to the same NaN), by value for strings."""
    xa, xb = np.asarray(x), np.asarray(y)
    if xa.shape != xb.shape:
        return False
    if xa.dtype.kind in "OSU" or xb.dtype.kind in "OSU":
        return xa.tolist() == xb.tolist()
    return xa.dtype == xb.dtype and xa.tobytes() == xb.tobytes()


class Compare:
    def __init__(self, skip_datasets):
        self.diffs, self.files, self.datasets, self.numbers = [], 0, 0, 0
        self.skip = set(s for s in skip_datasets.split(",") if s)

    def attrs(self, path, a, b):
        ka = {k for k in a.attrs.keys() if k not in SKIP_ATTRS}
        kb = {k for k in b.attrs.keys() if k not in SKIP_ATTRS}
        if ka != kb:
            self.diffs.append(f"{path}: attribute names {sorted(ka ^ kb)}")
        for k in ka & kb:
            if not same(a.attrs[k], b.attrs[k]):
                self.diffs.append(f"{path}@{k}: {str(a.attrs[k])[:60]} != {str(b.attrs[k])[:60]}")

    def h5(self, fa, fb, rel):
        with h5py.File(fa, "r") as A, h5py.File(fb, "r") as B:
            na, nb = set(), set()
            A.visit(na.add)
            B.visit(nb.add)
            if na != nb:
                self.diffs.append(f"{rel}: objects only in one: {sorted(na ^ nb)[:10]}")
            self.attrs(rel + ":/", A, B)
            for n in sorted(na & nb):
                oa, ob = A[n], B[n]
                self.attrs(f"{rel}:{n}", oa, ob)
                if isinstance(oa, h5py.Dataset):
                    self.datasets += 1
                    if f"{os.path.basename(rel)}:{n}" in self.skip:
                        continue
                    if not same(oa[()], ob[()]):
                        self.diffs.append(f"{rel}:{n}: values differ")

    def json(self, x, y, path):
        if isinstance(x, dict) and isinstance(y, dict):
            kx, ky = set(x) - SKIP_JSON, set(y) - SKIP_JSON
            if kx != ky:
                self.diffs.append(f"{path}: keys {sorted(kx ^ ky)}")
            for k in kx & ky:
                self.json(x[k], y[k], f"{path}.{k}")
        elif isinstance(x, list) and isinstance(y, list):
            if len(x) != len(y):
                self.diffs.append(f"{path}: length {len(x)} vs {len(y)}")
            for i, (u, v) in enumerate(zip(x, y)):
                self.json(u, v, f"{path}[{i}]")
        else:
            self.numbers += isinstance(x, (int, float))
            if x != y:
                self.diffs.append(f"{path}: {x!r} != {y!r}")

    def trees(self, a_root, b_root):
        for d, _, files in os.walk(a_root):
            for f in files:
                fa = os.path.join(d, f)
                rel = os.path.relpath(fa, a_root)
                if f.startswith(".") or f in ("STALE.txt", "summary.json"):
                    continue  # locks; a stage's summary.json is its log (wall time, rates, what a rerun reused)
                fb = os.path.join(b_root, rel)
                if not os.path.exists(fb):
                    self.diffs.append(f"{rel}: missing")
                    continue
                self.files += 1
                if f.endswith(".ckpt"):
                    (aa, ta), (ab, tb) = read_checkpoint(fa), read_checkpoint(fb)
                    if set(aa) != set(ab) or ta != tb:
                        self.diffs.append(f"{rel}: array names or texts differ")
                    for name in set(aa) & set(ab):
                        self.datasets += 1
                        keep = CKPT_WALL_CLOCK.get(name, slice(None))
                        if aa[name][keep] != ab[name][keep]:
                            self.diffs.append(f"{rel}: array {name} differs")
                elif f.endswith(".h5"):
                    self.h5(fa, fb, rel)
                elif f.endswith(".lock"):
                    # what ran and with what: stage definitions, executables, config values (the file hashes in the
                    # lock cover provenance times and differ by design)
                    la, lb = json.load(open(fa))["stages"], json.load(open(fb))["stages"]
                    if set(la) != set(lb):
                        self.diffs.append(f"{rel}: stages {sorted(set(la) ^ set(lb))}")
                    for st in set(la) & set(lb):
                        for key in ("definition", "exe", "config"):
                            if la[st].get(key) != lb[st].get(key):
                                self.diffs.append(f"{rel}: {st}.{key} differs")
                elif f.endswith(".json"):
                    self.json(json.load(open(fa)), json.load(open(fb)), rel)
                elif f.endswith(".csv"):
                    la, lb = open(fa).read().splitlines(), open(fb).read().splitlines()
                    hdr = la[0].split(",") if la else []
                    skip = {i for i, h in enumerate(hdr) if h in TIMING_CSV}
                    strip = lambda row: [c for i, c in enumerate(row.split(",")) if i not in skip]  # noqa: E731
                    if [strip(r) for r in la] != [strip(r) for r in lb]:
                        self.diffs.append(f"{rel}: rows differ")
                elif f in ("report.md", "index.html"):
                    ta = mask_report(open(fa, encoding="utf-8").read(), rel, self.diffs)
                    tb = mask_report(open(fb, encoding="utf-8").read(), rel, self.diffs)
                    if ta != tb:
                        la, lb = ta.splitlines(), tb.splitlines()
                        i = next((k for k, (u, v) in enumerate(zip(la, lb)) if u != v), min(len(la), len(lb)))
                        self.diffs.append(f"{rel}: text differs at line {i + 1}: "
                                          f"{(la[i] if i < len(la) else '')[:120]!r} != "
                                          f"{(lb[i] if i < len(lb) else '')[:120]!r}")
                elif open(fa, "rb").read() != open(fb, "rb").read():
                    self.diffs.append(f"{rel}: bytes differ")


def main():
    args = parse_args()
    rng = random.Random(args.seed)
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    log = open(os.path.join(args.work, "kill_test.log"), "w")

    def say(msg):
        print(msg, flush=True)
        log.write(msg + "\n")
        log.flush()

    ref = os.path.join(args.work, "A")
    clone = make_clone(args.config, os.path.join(args.work, "clone"))
    t0 = time.monotonic()
    r = subprocess.run(run_cmd(args, ref, clone), stdout=log, stderr=subprocess.STDOUT)
    full_s = time.monotonic() - t0
    if r.returncode != 0:
        say(f"FAIL: the uninterrupted run exited {r.returncode}")
        return 1
    say(f"uninterrupted run (config copied to {clone}): {full_s:.1f} s")

    problems, kills, kinds, opened, folders = [], 0, {"group": 0, "runner": 0}, 0, 0
    cmp = Compare(args.skip_datasets)
    while kills < args.kills:
        folders += 1
        folder = os.path.join(args.work, f"B{folders}")
        stall = 0
        while True:
            before = snapshot(folder, args.profile)
            # a kill before the running stage can finish loses that stage's work: delays grow while nothing advances,
            # so that the kills spread over the whole pipeline instead of all hitting its first stage
            delay = rng.uniform(0.2, 0.25 * full_s) + 1.5 * stall
            kind = "group" if rng.random() < 0.5 else "runner"
            if kills >= args.kills:
                delay = None  # enough kills: this folder's last attempt runs to the end
            p = subprocess.Popen(run_cmd(args, folder), stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
            try:
                rc = p.wait(timeout=delay)
            except subprocess.TimeoutExpired:
                rc = None
            if rc is not None:
                if rc != 0:
                    problems.append(f"{folder}: a run exited {rc} (see kill_test.log)")
                break
            if kind == "group":
                os.killpg(p.pid, signal.SIGKILL)
            else:
                os.kill(p.pid, signal.SIGKILL)
            p.wait()
            # runner alone: the stage gets SIGTERM from the kernel (PR_SET_PDEATHSIG) and must stop within 10 s;
            # process group: everything is already dying. Either way the next run starts once the session is empty
            # (a stage still shutting down holds its folder's lock, and the next run would rightly refuse it).
            deadline = time.monotonic() + 10
            while time.monotonic() < deadline:
                if subprocess.run(["pgrep", "-s", str(p.pid)], capture_output=True).returncode != 0:
                    break
                time.sleep(0.05)
            else:
                problems.append(f"{folder}: a stage outlived its killed runner by 10 s")
                try:
                    os.killpg(p.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass  # it ended just now
            kills += 1
            kinds[kind] += 1
            opened += check_h5_open(folder, problems)
            after = snapshot(folder, args.profile)
            stall = stall + 1 if after == before else 0
            say(f"kill {kills}: {kind} after {delay:.2f} s in {os.path.basename(folder)}, "
                f"{len(after[0])} stages finished")
        # the folder's run finished: nothing left to do, no temp file anywhere, outputs equal A's
        r = subprocess.run(run_cmd(args, folder), capture_output=True, text=True)
        if r.returncode != 0 or "ran 0 stages" not in r.stdout:
            problems.append(f"{folder}: the rerun after completion did work: {r.stdout[-300:]}")
        for d, _, files in os.walk(folder):
            problems += [f"{os.path.join(d, f)}: temp file left" for f in files if f.startswith(".tmp-")]
        before = len(cmp.diffs)
        cmp.trees(ref, folder)
        say(f"{os.path.basename(folder)} complete: {len(cmp.diffs) - before} differences from the uninterrupted run")

    for d in cmp.diffs:
        say(f"DIFF {d}")
    for pr in problems:
        say(f"PROBLEM {pr}")
    say(f"kills {kills} ({kinds['group']} process group, {kinds['runner']} runner only) in {folders} run folders; "
        f".h5 files opened after kills {opened}; files compared {cmp.files} ({cmp.datasets} datasets, "
        f"{cmp.numbers} JSON numbers); mismatches {len(cmp.diffs)}; problems {len(problems)}")
    return 1 if cmp.diffs or problems else 0


if __name__ == "__main__":
    sys.exit(main())
