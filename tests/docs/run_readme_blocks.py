#!/usr/bin/python3
"""Runs the shell blocks of README.md, so that the README cannot drift from the program.

Usage: run_readme_blocks.py SOURCE_DIR BUILD_DIR SCRATCH_DIR

Every code block of README.md (an indented block after a blank line, or a fenced block) is
a shell block unless a marker comment stands on the line before it (blank lines between are
allowed):

    <!-- docs-test: skip: REASON -->       a command that runs too long for this test, or
                                           needs what a test machine lacks (Slurm, a host)
    <!-- docs-test: not shell: WHAT -->    Python source, a file tree, ...

Each unmarked shell block runs with bash (-e, -o pipefail) in SCRATCH_DIR, which holds
`build` (a link to BUILD_DIR), `models`, `examples`, `scripts` and `viz` (links into
SOURCE_DIR), so the commands run as written from the root of a checkout. A block fails the
test on a non-zero exit, on a message about an unknown flag, or when it runs longer than
BLOCK_TIMEOUT_S. A skipped block still has its flags checked: each command that calls an
executable of the build (build/NAME ...) must name an executable that exists, and every
--flag it gives must be one that the executable's --help lists.

The table after the marker <!-- docs-test: flags --> says which executable takes which
flags: each row lists flags (`--name`) and the executables (`name`, or `bench/name`) that
take them. For every executable the flags of its rows together must be exactly the options
its --help lists (beside --help itself).

Prints what it ran, what it skipped and why, and a last line with the counts; exit status 0
when everything passed, 1 otherwise, 2 on bad arguments. Standard library only.
"""

import os
import re
import shlex
import shutil
import subprocess
import sys
import time

# A block must finish within this wall time (s): the test runs the quick blocks only, and
# marks the rest as skipped in the README itself.
BLOCK_TIMEOUT_S = 60
# Messages of an unknown or mistyped flag (src/app/cli.h, unknownFlagMessage; CLI11).
UNKNOWN_FLAG = re.compile(r"unknown flag|did you mean|The following argument was not expected")
MARKER = re.compile(r"<!--\s*docs-test:\s*(skip|not shell):\s*(.*?)\s*-->")
FLAGS_MARKER = "<!-- docs-test: flags -->"
# An option line of CLI11's --help: "  --name ..." or "  -h,--help ...".
HELP_OPTION = re.compile(r"^\s+(?:-\w,)?--([A-Za-z][A-Za-z0-9-]*)", re.M)
# A flag token on a command line: --name, --name=value.
FLAG = re.compile(r"^--([A-Za-z][A-Za-z0-9-]*)")
LINKS = ("models", "examples", "scripts", "viz")


def blocks(text):
    """The code blocks of a Markdown text: (first line number, code, marker or None)."""
    lines = text.split("\n")
    out = []
    marker = None
    i = 0
    while i < len(lines):
        line = lines[i]
        m = MARKER.search(line)
        if m:
            marker = (m.group(1), m.group(2))
            i += 1
            continue
        if line.strip().startswith("```"):
            start = i + 1
            i += 1
            while i < len(lines) and not lines[i].strip().startswith("```"):
                i += 1
            out.append((start + 1, "\n".join(lines[start:i]), marker))
            marker = None
            i += 1
            continue
        if line.startswith("    ") and line.strip() and (i == 0 or not lines[i - 1].strip()):
            start = i
            body = []
            while i < len(lines) and (lines[i].startswith("    ") or not lines[i].strip()):
                body.append(lines[i][4:])
                i += 1
            while body and not body[-1].strip():
                body.pop()
            out.append((start + 1, "\n".join(body), marker))
            marker = None
            continue
        if line.strip():
            marker = None  # a marker belongs to the block right after it
        i += 1
    return out


def commands(code):
    """The command lines of a shell block (continuations joined, comments dropped)."""
    joined = re.sub(r"\\\n", " ", code)
    out = []
    for line in joined.split("\n"):
        try:
            words = shlex.split(line, comments=True)
        except ValueError:
            continue
        if words:
            out.append(words)
    return out


def help_flags(exe, cache):
    """The --flags that `exe --help` lists (None when it does not run)."""
    if exe not in cache:
        try:
            r = subprocess.run([exe, "--help"], capture_output=True, text=True, timeout=30)
            cache[exe] = set(HELP_OPTION.findall(r.stdout)) - {"help"} \
                if r.returncode == 0 else None
        except OSError:
            cache[exe] = None
    return cache[exe]


def check_flags(code, build_dir, cache):
    """Problems of the build executables' command lines in `code`, without running them."""
    problems = []
    for words in commands(code):
        for k, w in enumerate(words):
            if not w.startswith("build/"):
                continue
            exe = os.path.join(build_dir, w[len("build/"):])
            sub = words[k + 1:]
            if sub and sub[0] == "merge":  # sweep merge: a subcommand with its own flags
                sub = sub[1:]
            # Arguments after "--" belong to another program (sweep's runs).
            if "--" in sub:
                sub = sub[:sub.index("--")]
            known = help_flags(exe, cache)
            if known is None:
                problems.append("%s: no executable, or its --help fails" % w)
                continue
            for a in sub:
                f = FLAG.match(a)
                if f and f.group(1) not in known:
                    problems.append("%s: --%s is not in its --help" % (w, f.group(1)))
    return problems


def flags_table(text):
    """{executable: set of flags} from the table after FLAGS_MARKER (None: no table)."""
    if FLAGS_MARKER not in text:
        return None
    rows = text.split(FLAGS_MARKER, 1)[1].lstrip("\n").split("\n")
    table = {}
    for row in rows:
        if not row.startswith("|"):
            break
        cells = row.strip().strip("|").split("|")
        if len(cells) < 2:
            continue
        flags = set(re.findall(r"`--([A-Za-z][A-Za-z0-9-]*)`", cells[0]))
        for exe in re.findall(r"`([A-Za-z0-9_/]+)`", cells[1]):
            table.setdefault(exe, set()).update(flags)
    return table


def check_flags_table(text, build_dir, cache):
    """Problems of the README's flags table against every listed executable's --help."""
    table = flags_table(text)
    if table is None:
        return ["README.md has no %s table" % FLAGS_MARKER]
    problems = []
    for exe, flags in sorted(table.items()):
        known = help_flags(os.path.join(build_dir, exe), cache)
        if known is None:
            problems.append("flags table: %s: no executable, or its --help fails" % exe)
            continue
        for f in sorted(flags - known):
            problems.append("flags table: %s lists --%s, which %s --help does not" % (exe, f, exe))
        for f in sorted(known - flags):
            problems.append("flags table: %s --help has --%s, which the table does not list"
                            % (exe, f))
    print("flags      %d executables of the flags table checked against their --help"
          % len(table))
    return problems


def prepare(scratch, source_dir, build_dir):
    if os.path.isdir(scratch):
        shutil.rmtree(scratch)
    os.makedirs(scratch)
    os.symlink(os.path.abspath(build_dir), os.path.join(scratch, "build"))
    for name in LINKS:
        os.symlink(os.path.join(os.path.abspath(source_dir), name), os.path.join(scratch, name))


def main(argv):
    if len(argv) != 4:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    source_dir, build_dir, scratch = argv[1:]
    readme = os.path.join(source_dir, "README.md")
    with open(readme) as f:
        text = f.read()
    found = blocks(text)
    prepare(scratch, source_dir, build_dir)
    env = dict(os.environ, PYTHONPATH=os.path.join(os.path.abspath(build_dir), "python"),
               MPLBACKEND="Agg")
    cache = {}
    failures = check_flags_table(text, build_dir, cache)
    ran = skipped = other = 0
    for line, code, marker in found:
        where = "README.md:%d" % line
        first = code.strip().split("\n")[0]
        if marker and marker[0] == "not shell":
            other += 1
            print("not shell  %s (%s)" % (where, marker[1]))
            continue
        if marker and marker[0] == "skip":
            skipped += 1
            print("skipped    %s: %s\n           because: %s" % (where, first, marker[1]))
            for p in check_flags(code, build_dir, cache):
                failures.append("%s (skipped block, flags checked): %s" % (where, p))
            continue
        ran += 1
        t0 = time.monotonic()
        try:
            r = subprocess.run(["bash", "-e", "-o", "pipefail", "-c", code], cwd=scratch,
                               env=env, capture_output=True, text=True,
                               timeout=BLOCK_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            failures.append("%s: %s: still running after %d s; mark it "
                            "<!-- docs-test: skip: ... --> or shorten it"
                            % (where, first, BLOCK_TIMEOUT_S))
            continue
        wall = time.monotonic() - t0
        print("ran        %s: %s (exit %d, %.1f s)" % (where, first, r.returncode, wall))
        if r.returncode != 0:
            tail = "\n".join((r.stderr or r.stdout).strip().split("\n")[-5:])
            failures.append("%s: %s: exit %d\n%s" % (where, first, r.returncode, tail))
        elif UNKNOWN_FLAG.search(r.stderr):
            failures.append("%s: %s: %s" % (where, first, UNKNOWN_FLAG.search(r.stderr).group(0)))
    for f in failures:
        print("FAIL " + f, file=sys.stderr)
    print("%d blocks run, %d skipped (flags checked), %d not shell; %d failures"
          % (ran, skipped, other, len(failures)))
    return 1 if failures or ran == 0 else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
