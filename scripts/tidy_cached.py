#!/usr/bin/env python3
"""Runs clang-tidy on translation units, skipping those it has already passed unchanged.

Usage: tidy_cached.py BUILD_DIR [clang-tidy options...] -- FILE...

A unit is skipped when clang-tidy passed it before with exactly the same inputs: the
clang-tidy version, the repository's .clang-tidy, this script, the options given here, the
unit's compile command, its preprocessed source (every header it includes, expanded), and
the text of each file of the repository it reads, as written (comments such as NOLINT, and
what the compiler's preprocessor left out, such as `#ifdef __clang__` blocks). Any change to
one of them changes the key, and the unit is checked again, so a skip is as good as a run. Paths
under the repository are written relative to it before hashing, so another clone of the same
commit reuses the results.

The clang-tidy run is $SCENEKB_CLANG_TIDY, else clang-tidy-22 (scripts/lint chooses).
Only passes are remembered: a unit with findings is checked again every time. The cache is
$SCENEKB_TIDY_CACHE, else ~/.cache/scenekb/clang-tidy; delete it to check everything again.
Exit status: 0 if every unit passed, 1 otherwise. Findings go to stdout, as clang-tidy's.
"""

import concurrent.futures
import hashlib
import json
import os
import re
import shlex
import subprocess
import sys


def preprocess_command(entry):
    """The unit's compile command made to write its preprocessed source to stdout."""
    args = shlex.split(entry["command"]) if "command" in entry else list(entry["arguments"])
    out = []
    skip = False
    for a in args:
        if skip:
            skip = False
            continue
        if a == "-o":
            skip = True
            continue
        if a == "-c":
            continue
        out.append(a)
    # -H lists every header read on stderr (the repository's are hashed as written, below).
    # Comments (-C) would do for NOLINT, but make a PCL unit's preprocessing half as dear
    # again, and the files' own text holds more.
    return out + ["-E", "-P", "-H", "-o", "-"]


# A header -H lists: dots for the depth of inclusion, a space, the path.
INCLUDED = re.compile(rb"^\.+ (.+)$", re.MULTILINE)


def repository_files(included, entry, root):
    """The unit's source and the headers under the repository that it reads."""
    found = {os.path.realpath(os.path.join(entry["directory"], entry["file"]))}
    for m in INCLUDED.finditer(included):
        path = m.group(1).decode(errors="replace")
        found.add(os.path.realpath(os.path.join(entry["directory"], path)))
    return sorted(p for p in found if p.startswith(root + os.sep) and os.path.isfile(p))


def unit_key(entry, root, tool_id, options):
    pre = subprocess.run(preprocess_command(entry), cwd=entry["directory"], capture_output=True)
    if pre.returncode != 0:
        return None  # let clang-tidy report the problem
    h = hashlib.sha256()
    command = entry["command"] if "command" in entry else " ".join(entry["arguments"])
    # -Werror cannot change whether a unit passes: clang-tidy runs with -Wno-error (below),
    # and .clang-tidy has WarningsAsErrors: '*', so a warning it reports fails the unit
    # either way. Leaving it out of the key lets a local lint (build/release without
    # SCENEKB_WERROR) warm the cache for CI (with it).
    command = command.replace(" -Werror ", " ")
    for part in (tool_id, " ".join(options), command):
        h.update(part.replace(root, "<root>").encode())
        h.update(b"\0")
    h.update(pre.stdout.replace(root.encode(), b"<root>"))
    # Each file of ours as written: the preprocessed text has no comments (a NOLINT removed
    # must change the key), its lines are not the file's (NOLINTNEXTLINE depends on them),
    # and it is the compiler's (g++), without our `#ifdef __clang__` blocks.
    for path in repository_files(pre.stderr, entry, root):
        h.update(os.path.relpath(path, root).encode() + b"\0")
        with open(path, "rb") as f:
            h.update(f.read())
        h.update(b"\0")
    return h.hexdigest()


def main():
    argv = sys.argv[1:]
    if "--" not in argv or len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    split = argv.index("--")
    build_dir, options, files = argv[0], argv[1:split], argv[split + 1:]
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    with open(os.path.join(build_dir, "compile_commands.json")) as f:
        commands = {os.path.realpath(e["file"]): e for e in json.load(f)}
    tidy = os.environ.get("SCENEKB_CLANG_TIDY") or "clang-tidy-22"
    version = subprocess.run([tidy, "--version"], capture_output=True, text=True).stdout
    # The key holds the tool, its configuration and this script (its fixed flags).
    with open(os.path.join(root, ".clang-tidy")) as f:
        tool_id = version + f.read()
    with open(os.path.abspath(__file__)) as f:
        tool_id += f.read()
    cache = os.environ.get("SCENEKB_TIDY_CACHE") or os.path.join(
        os.path.expanduser("~"), ".cache", "scenekb", "clang-tidy")
    os.makedirs(cache, exist_ok=True)

    def check(path):
        entry = commands.get(os.path.realpath(path))
        key = unit_key(entry, root, tool_id, options) if entry else None
        if key and os.path.exists(os.path.join(cache, key)):
            return path, True, "", True
        # Without -Wno-error, -Werror made clang 22 fail units on a warning that it does not
        # report otherwise (Google Benchmark's __COUNTER__, a C2y extension to -Wpedantic).
        run = subprocess.run([tidy, "-p", build_dir, "--quiet", "--extra-arg=-Wno-error",
                              *options, path],
                             capture_output=True, text=True)
        # clang-tidy counts the (suppressed) warnings of system headers on stderr.
        noise = re.compile(r"^\d+ warnings? generated\.$")
        stderr = "\n".join(l for l in run.stderr.splitlines() if not noise.match(l))
        ok = run.returncode == 0 and not run.stdout.strip()
        if ok and key:
            with open(os.path.join(cache, key), "w") as marker:
                marker.write(path + "\n")
        return path, ok, run.stdout + stderr, False

    failed = 0
    skipped = 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        for path, ok, output, cached in pool.map(check, files):
            skipped += cached
            if output.strip():
                print(output.rstrip())
            if not ok:
                failed += 1
    print(f"clang-tidy: {len(files)} units, {skipped} unchanged since they last passed, "
          f"{failed} with findings", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
