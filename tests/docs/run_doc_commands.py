#!/usr/bin/env python3
"""Runs every command the documentation shows, as written.

A command is a line that starts with "$ " inside a fenced code block of README.md,
CONTRIBUTING.md or docs/*.md. It runs with bash from a scratch copy of the project's root (the
tracked folders it reads are linked in, so files it writes land in the scratch folder, never in
the tree), with `maglev` meaning build/bin/maglev. It must exit 0, or the code that a trailing
"# exit N" on its line names. Commands run in document order per file, so a `cat` or a
written file can feed the next one.

Skipped, and said so (SKIP_PREFIXES): commands that take minutes or rebuild the tree (scripts/dev
... builds and benchmarks, the full calibration), and commands naming ../shared when the shared
folder is absent (a clone without it).

usage: run_doc_commands.py PROJECT_ROOT BUILD_DIR
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

SKIP_PREFIXES = (
    "scripts/dev",  # set-up, build, the whole suite, benchmarks: minutes each
    "build/bin/bench_",  # benchmarks
    "maglev calibrate",  # the full calibration search
)
TIMEOUT_S = 120  # the longest documented command (reproduce --sweep) takes seconds
LINKED = ("config", "tests", "src", "docs", "cmake", "bench")


def commands(path):
    """(line number, command) of each "$ " line inside a fenced block of `path`."""
    out, fenced = [], False
    with open(path, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            if line.lstrip().startswith("```"):
                fenced = not fenced
                continue
            if fenced and line.startswith("$ "):
                out.append((n, line[2:].rstrip("\n")))
    return out


def expected_exit(cmd):
    m = re.search(r"#\s*exit\s+(\d+)\s*$", cmd)
    return int(m.group(1)) if m else 0


def main():
    root, build = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    shared = os.path.join(os.path.dirname(root), "shared")
    docs = [os.path.join(root, "README.md"), os.path.join(root, "CONTRIBUTING.md")]
    docs += sorted(os.path.join(root, "docs", f) for f in os.listdir(os.path.join(root, "docs"))
                   if f.endswith(".md"))
    scratch = tempfile.mkdtemp(prefix="maglev_doc_commands_")
    work = os.path.join(scratch, "root")
    os.mkdir(work)
    for name in LINKED:
        if os.path.exists(os.path.join(root, name)):
            os.symlink(os.path.join(root, name), os.path.join(work, name))
    os.makedirs(os.path.join(work, "build"))
    os.symlink(os.path.join(build, "bin"), os.path.join(work, "build", "bin"))
    if os.path.isdir(shared):
        os.symlink(shared, os.path.join(scratch, "shared"))
    env = dict(os.environ)
    env["PATH"] = os.path.join(build, "bin") + os.pathsep + env.get("PATH", "")
    passed = failed = skipped = 0
    try:
        for doc in docs:
            rel = os.path.relpath(doc, root)
            for n, cmd in commands(doc):
                where = f"{rel}:{n}"
                if cmd.startswith(SKIP_PREFIXES):
                    print(f"skip {where}: {cmd} (takes minutes: SKIP_PREFIXES)")
                    skipped += 1
                    continue
                if "../shared" in cmd and not os.path.isdir(shared):
                    print(f"skip {where}: {cmd} (no ../shared in this checkout)")
                    skipped += 1
                    continue
                want = expected_exit(cmd)
                try:
                    r = subprocess.run(["bash", "-c", cmd], cwd=work, env=env, timeout=TIMEOUT_S,
                                       stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                       text=True)
                    code, err = r.returncode, r.stderr.strip().splitlines()
                except subprocess.TimeoutExpired:
                    code, err = "timeout", [f"over {TIMEOUT_S} s"]
                if code == want:
                    print(f"ok   {where}: {cmd}")
                    passed += 1
                else:
                    print(f"FAIL {where}: {cmd}: exit {code}, expected {want}: "
                          f"{err[-1] if err else ''}")
                    failed += 1
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    print(f"{passed} passed, {failed} failed, {skipped} skipped")
    sys.exit(1 if failed or passed == 0 else 0)


main()
