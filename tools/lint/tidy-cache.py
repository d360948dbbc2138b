#!/usr/bin/env python3
"""Keys of clang-tidy's inputs, for tools/lint/run-clang-tidy.sh's cache of clean files.

    tidy-cache.py keys DB ROOT FILE...   prints "KEY FILE" for every FILE it could key

A file's key is the SHA-256 of everything clang-tidy's verdict on it depends on:
  - the translation unit after clang's preprocessor (clang++ -E with the file's own compile
    command from the database DB): the file and every header it includes, as clang sees
    them, with line markers (the header filter goes by header paths);
  - the compile command itself (language standard, target, warnings-as-errors...);
  - every .clang-tidy from ROOT down to the file's folder (the nearest one is clang-tidy's
    configuration, and it may inherit its parents'), and `clang-tidy --version`.
ROOT (the checkout) is replaced by a placeholder everywhere before hashing, so that a
clean clone in another folder computes the same keys. A file that clang cannot
preprocess gets no key and is simply analysed. The cache stays sound as long as nothing
else feeds clang-tidy: a key that matches is the same input to the same tool version
under the same configuration, so the same (zero) findings.
"""

import concurrent.futures
import hashlib
import json
import os
import shlex
import subprocess
import sys

PLACEHOLDER = b"@PRIMSHADE_ROOT@"


def compile_args(entry):
    args = entry.get("arguments") or shlex.split(entry["command"])
    while args and os.path.basename(args[0]) == "ccache":  # a compiler launcher
        args = args[1:]
    kept, skip = [], False
    for a in args[1:]:
        if skip:
            skip = False
            continue
        if a in ("-o", "-MT", "-MF", "-MQ"):  # outputs and dependency files: not inputs
            skip = True
            continue
        if a in ("-c", "-MD", "-MMD") or a.startswith("-o"):
            continue
        kept.append(a)
    return kept


def configs(rel, root):
    """The .clang-tidy files from ROOT down to the folder of `rel`, their paths and bytes."""
    parts = os.path.dirname(rel).split(os.sep) if os.path.dirname(rel) else []
    found = b""
    for depth in range(len(parts) + 1):
        folder = os.path.join(root, *parts[:depth])
        path = os.path.join(folder, ".clang-tidy")
        if os.path.isfile(path):
            found += os.path.relpath(path, root).encode() + b"\0" + open(path, "rb").read() + b"\0"
    return found


def key_of(entry, rel, root, fixed):
    args = compile_args(entry)
    command = ["clang++"] + args + ["-E", "-w", "-Wno-unknown-warning-option", "-o", "-"]
    try:
        run = subprocess.run(command, cwd=entry.get("directory", root), capture_output=True, timeout=600)
    except (OSError, subprocess.TimeoutExpired):
        return None
    if run.returncode != 0:
        return None
    root_bytes = root.encode()
    h = hashlib.sha256()
    h.update(fixed)
    h.update(configs(rel, root))
    h.update(" ".join(args).encode().replace(root_bytes, PLACEHOLDER))
    h.update(b"\0")
    h.update(run.stdout.replace(root_bytes, PLACEHOLDER))
    return h.hexdigest()


def main():
    if len(sys.argv) < 4 or sys.argv[1] != "keys":
        print(__doc__, file=sys.stderr)
        return 2
    db_path, root = sys.argv[2], os.path.realpath(sys.argv[3])
    files = sys.argv[4:]
    entries = {}
    for entry in json.load(open(db_path)):
        f = os.path.normpath(os.path.join(entry.get("directory", ""), entry["file"]))
        rel = os.path.relpath(os.path.realpath(f), root)
        entries.setdefault(rel, entry)
    version = subprocess.run(["clang-tidy", "--version"], capture_output=True).stdout
    fixed = hashlib.sha256(version).digest()
    jobs = int(os.environ.get("PRIMSHADE_TIDY_JOBS", os.cpu_count() or 2))
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        keyed = {f: pool.submit(key_of, entries[f], f, root, fixed) for f in files if f in entries}
        for f, future in keyed.items():
            key = future.result()
            if key is not None:
                print(key, f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
