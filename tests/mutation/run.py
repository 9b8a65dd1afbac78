#!/usr/bin/python3
"""Plant single bugs in a copy of the source tree and report which ones the default suite misses.

For each mutation of tests/mutation/mutations.py, one at a time: the text is replaced in a copy
of the tree (under --work, outside the repository), the copy is rebuilt incrementally (ccache),
the tests the mutation names in `expect` run first and, if they all pass, the whole default suite
(`ctest -LE slow`); then the file is put back. A mutation is *caught* when a test fails, *survived*
when the whole default suite passes, *n/a* when its text is no longer in the code exactly as listed,
and *no-build* when the mutated tree does not compile. Not part of the default suite: it rebuilds
and reruns the suite once per surviving mutation (about as long as the suite itself each).

Exit status: 0 when no mutation survived, 1 when one did, 2 on bad usage or a broken baseline.
"""
import argparse
import filecmp
import json
import os
import re
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from mutations import MUTATIONS  # noqa: E402


def log(msg):
    print(msg, flush=True)


def source_files(repo):
    """Tracked and untracked-but-not-ignored files of the working tree (what a build would see);
    every file outside build*/ directories when the tree is not a git checkout."""
    git = subprocess.run(["git", "-C", repo, "rev-parse", "--show-toplevel"], capture_output=True, text=True)
    if git.returncode == 0 and os.path.samefile(git.stdout.strip(), repo):
        out = subprocess.run(["git", "-C", repo, "ls-files", "-z", "--cached", "--others",
                              "--exclude-standard"], check=True, capture_output=True).stdout
        return [f for f in out.decode().split("\0") if f and os.path.isfile(os.path.join(repo, f))]
    files = []
    for root, dirs, names in os.walk(repo):
        dirs[:] = [d for d in dirs if not d.startswith("build") and d != ".git"]
        files += [os.path.relpath(os.path.join(root, n), repo) for n in names]
    return files


def sync_tree(repo, dest, keep):
    """Copies the working tree into dest, touching only files whose content differs (so the copy's
    build stays incremental across runs) and removing files the tree no longer has (except under
    `keep`, the copy's build directory)."""
    files = set(source_files(repo))
    os.makedirs(dest, exist_ok=True)
    changed = 0
    for f in files:
        src, dst = os.path.join(repo, f), os.path.join(dest, f)
        if os.path.exists(dst) and filecmp.cmp(src, dst, shallow=False):
            continue
        os.makedirs(os.path.dirname(dst), exist_ok=True)
        shutil.copy2(src, dst)
        os.utime(dst)  # newer than any object built from the old content
        changed += 1
    for root, dirs, names in os.walk(dest):
        if os.path.abspath(root) == os.path.abspath(dest) and keep in dirs:
            dirs.remove(keep)
        for n in names:
            rel = os.path.relpath(os.path.join(root, n), dest)
            if rel not in files:
                os.remove(os.path.join(root, n))
    return changed


def run(cmd, cwd=None, timeout=None, env=None):
    t0 = time.time()
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout,
                       env=env if env is not None else os.environ)
    return p.returncode, p.stdout + p.stderr, time.time() - t0


def build(build_dir, jobs, targets=()):
    cmd = ["nice", "-n", "10", "cmake", "--build", build_dir, f"-j{jobs}"]
    if targets:
        cmd += ["--target", *targets]
    return run(cmd)


def executables_of(build_dir, regex):
    """Build targets of the test executables that hold the tests matching `regex` (and the
    brisance binary, which the CLI and service tests start)."""
    p = subprocess.run(["ctest", "--test-dir", build_dir, "--show-only=json-v1", "-R", regex],
                       capture_output=True, text=True)
    if p.returncode:
        return []
    tests = json.loads(p.stdout).get("tests", [])
    # An executable of the build tree anywhere in the command (the MPI tests start under mpirun).
    root = os.path.abspath(build_dir) + os.sep
    targets = {os.path.basename(c) for t in tests for c in t.get("command", [])
               if os.path.abspath(c).startswith(root)}
    return sorted(targets | {"brisance"}) if targets else []


def failed_tests(build_dir):
    path = os.path.join(build_dir, "Testing", "Temporary", "LastTestsFailed.log")
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return [line.strip().split(":", 1)[-1] for line in f if line.strip()]


def ctest(build_dir, jobs, regex=None, stop_early=True, timeout_s=600):
    cmd = ["nice", "-n", "10", "ctest", "--test-dir", build_dir, "-LE", "slow", f"-j{jobs}",
           "--timeout", str(timeout_s)]
    if regex:
        cmd += ["-R", regex]
    if stop_early:
        cmd += ["--stop-on-failure"]
    env = dict(os.environ, OMP_WAIT_POLICY="passive")
    failed_log = os.path.join(build_dir, "Testing", "Temporary", "LastTestsFailed.log")
    if os.path.exists(failed_log):
        os.remove(failed_log)
    code, out, secs = run(cmd, env=env)
    ran = re.search(r"(\d+)% tests passed, (\d+) tests failed out of (\d+)", out)
    total = int(ran.group(3)) if ran else 0
    return code, failed_tests(build_dir), total, secs, out


def plant(path, m):
    """Applies the mutation (or the first of its `alt` forms whose text occurs as listed, for code
    that has been rearranged since); returns the original text, or None and the count found."""
    with open(path) as f:
        text = f.read()
    found = text.count(m["find"])
    for form in [m] + m.get("alt", []):
        n = text.count(form["find"])
        if n != form["count"]:
            continue
        nth = form.get("nth")
        if nth is None:
            mutated = text.replace(form["find"], form["replace"])
        else:
            at = -1
            for _ in range(nth):
                at = text.index(form["find"], at + 1)
            mutated = text[:at] + form["replace"] + text[at + len(form["find"]):]
        with open(path, "w") as f:
            f.write(mutated)
        return text, n
    return None, found


def last_line(out):
    lines = out.strip().splitlines()
    return lines[-1][:120] if lines else ""


def restore(path, text):
    with open(path, "w") as f:
        f.write(text)


def plant_together(chosen, src, bld, jobs):
    """--together: every mutation planted at once, one build, one whole default suite."""
    planted, originals = [], []
    try:
        for m in chosen:
            path = os.path.join(src, m["file"])
            original, found = plant(path, m) if os.path.exists(path) else (None, 0)
            if original is None:
                log(f'{m["id"]}: n/a (text found {found}x, listed {m["count"]}x)')
                continue
            planted.append(m["id"])
            originals.append((path, original))
        log(f"planted together: {', '.join(planted)}")
        code, out, secs = build(bld, jobs)
        if code:
            log("the mutated copy does not build:\n" + out[-3000:])
            return 2
        code, failed, total, secs, out = ctest(bld, jobs, stop_early=False)
        if code and not failed:
            failed = ["(ctest failed: " + out.strip().splitlines()[-1][:80] + ")"]
    finally:
        for path, original in reversed(originals):  # the first original is the file as it was
            restore(path, original)
    build(bld, jobs)
    if failed:
        log(f"{len(planted)} planted together: {len(failed)} of {total} tests fail ({secs:.0f} s): "
            + ", ".join(failed))
        return 0
    log(f"{len(planted)} planted together: all {total} tests pass ({secs:.0f} s): the default "
        "suite notices none of them (unless one hides another)")
    return 1


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--work", default=os.path.join("/tmp", f"brisance-mutation-{os.getuid()}"),
                    help="the copy of the tree, with its build in build/ (default: %(default)s)")
    ap.add_argument("--tree", default="",
                    help="source tree to copy (default: the checkout holding this script); e.g. an "
                         "older revision exported with git archive, to see what its tests missed")
    ap.add_argument("--only", default="", help="regex of mutation ids to run")
    ap.add_argument("--list", action="store_true", help="list the mutations and exit")
    ap.add_argument("--jobs", type=int, default=2, help="build and ctest parallelism (default 2)")
    ap.add_argument("--full", action="store_true",
                    help="always run the whole default suite and list every failing test "
                         "(default: stop at the first failure)")
    ap.add_argument("--skip-baseline", action="store_true",
                    help="do not run the unmutated suite first (it must pass for a report to mean anything)")
    ap.add_argument("--report", default="", help="also write the report (markdown) to this file")
    ap.add_argument("--together", action="store_true",
                    help="plant every chosen mutation at once and run the whole default suite once: "
                         "a quick screen of a tree whose suite is expected to miss them all (when it "
                         "passes, no test notices any of them, unless one bug hides another; when it "
                         "fails, the failed tests are listed: check those mutations one at a time)")
    args = ap.parse_args()

    chosen = [m for m in MUTATIONS if re.search(args.only, m["id"])]
    if args.list:
        for m in chosen:
            log(f'{m["id"]:38s} {m["kind"]:10s} {m["file"]}: {m["what"]}')
        return 0
    if not chosen:
        log(f"no mutation id matches '{args.only}'")
        return 2

    repo = os.path.abspath(args.tree) if args.tree else subprocess.run(
        ["git", "-C", HERE, "rev-parse", "--show-toplevel"], check=True, capture_output=True,
        text=True).stdout.strip()
    # The copy keeps the tree's layout (its build directory inside it, as in a checkout) and
    # ccache's base_dir is the copy, so the compiler sees the same relative paths as in the
    # developer's own build and most objects come from the cache.
    src = os.path.abspath(args.work)
    bld = os.path.join(src, "build")
    os.environ["CCACHE_BASEDIR"] = src
    changed = sync_tree(repo, src, "build")
    log(f"copy of {repo} in {src} ({changed} files updated)")
    if not os.path.exists(os.path.join(bld, "CMakeCache.txt")):
        code, out, _ = run(["cmake", "-S", src, "-B", bld, "-DCMAKE_BUILD_TYPE=Release",
                            "-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"])
        if code:
            log(out[-3000:])
            return 2
    code, out, secs = build(bld, args.jobs)
    if code:
        log("the unmutated copy does not build:\n" + out[-3000:])
        return 2
    log(f"built in {secs:.0f} s")
    if not args.skip_baseline:
        code, failed, total, secs, out = ctest(bld, args.jobs, stop_early=False)
        if code:
            log(f"the unmutated default suite fails ({', '.join(failed) or out[-2000:]}): no report")
            return 2
        log(f"baseline: {total} tests pass in {secs:.0f} s")

    if args.together:
        return plant_together(chosen, src, bld, args.jobs)

    rows = []
    for m in chosen:
        path = os.path.join(src, m["file"])
        original, found = plant(path, m) if os.path.exists(path) else (None, 0)
        if original is None:
            rows.append((m, "n/a", f"text found {found}× (listed {m['count']}×)", 0.0))
            log(f'{m["id"]}: n/a')
            continue
        t0 = time.time()
        try:
            # The tests meant to catch it first, with only their executables rebuilt: a header
            # change then costs the engine and one test executable, not the whole tree.
            caught_by, total = [], 0
            targets = executables_of(bld, m["expect"]) if m.get("expect") and not args.full else []
            if targets:
                code, out, _ = build(bld, args.jobs, targets)
                if code:
                    rows.append((m, "no-build", last_line(out), time.time() - t0))
                    log(f'{m["id"]}: does not build')
                    continue
                code, caught_by, total, _, _ = ctest(bld, args.jobs, regex=m["expect"], stop_early=False)
                if total == 0:
                    caught_by = []
            if not caught_by:
                code, out, _ = build(bld, args.jobs)
                if code:
                    rows.append((m, "no-build", last_line(out), time.time() - t0))
                    log(f'{m["id"]}: does not build')
                    continue
                code, caught_by, total, _, out = ctest(bld, args.jobs, stop_early=not args.full)
                if code and not caught_by:
                    caught_by = ["(ctest failed: " + out.strip().splitlines()[-1][:80] + ")"]
            status = "caught" if caught_by else "SURVIVED"
            rows.append((m, status, ", ".join(caught_by), time.time() - t0))
            log(f'{m["id"]}: {status} {", ".join(caught_by)} ({time.time() - t0:.0f} s)')
        finally:
            restore(path, original)
    # Leave the copy's build matching the tree again.
    build(bld, args.jobs)

    survived = [r for r in rows if r[1] == "SURVIVED"]
    lines = ["| mutation | kind | bug | result | caught by |", "|---|---|---|---|---|"]
    for m, status, detail, secs in rows:
        lines.append(f'| `{m["id"]}` | {m["kind"]} | {m["what"]} | {status} | {detail} |')
    lines.append("")
    n_caught = sum(r[1] == "caught" for r in rows)
    lines.append(f"{n_caught} of {len(rows)} caught, {len(survived)} survived, "
                 f"{sum(r[1] == 'n/a' for r in rows)} n/a, {sum(r[1] == 'no-build' for r in rows)} did not build.")
    report = "\n".join(lines)
    log("\n" + report)
    if args.report:
        with open(args.report, "w") as f:
            f.write(report + "\n")
    return 1 if survived else 0


if __name__ == "__main__":
    sys.exit(main())
