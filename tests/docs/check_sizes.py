#!/usr/bin/env python3
"""Files stay readable (issue 18): no source file over 900 lines, no editor UI file
(src/editor_ui) over 600. `check_sizes.py SOURCE_DIR`; one line per file over its limit,
exit 1 when there is any."""
import os
import subprocess
import sys

ROOT = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else ".")
SOURCE = (".cpp", ".hpp", ".h", ".glsl", ".py", ".pyi", ".sh")


def tracked():
    out = subprocess.run(["git", "-C", ROOT, "ls-files", "--cached", "--others", "--exclude-standard"],
                         capture_output=True, text=True)
    if out.returncode == 0:
        return out.stdout.split()
    found = []  # not a git checkout (a source tarball): every file below ROOT
    for base, dirs, files in os.walk(ROOT):
        dirs[:] = [d for d in dirs if not d.startswith(("build", "."))]
        found += [os.path.relpath(os.path.join(base, f), ROOT) for f in files]
    return found


over = []
count = 0
for rel in tracked():
    if not rel.endswith(SOURCE) or not os.path.isfile(os.path.join(ROOT, rel)):
        continue
    count += 1
    with open(os.path.join(ROOT, rel), encoding="utf-8", errors="replace") as fh:
        lines = sum(1 for _ in fh)
    limit = 600 if rel.startswith("src/editor_ui/") else 900
    if lines > limit:
        over.append(f"{rel}: {lines} lines, over the limit of {limit}")
for line in over:
    print(line)
print(f"check_sizes: {count} source files, {len(over)} over their limit")
sys.exit(1 if over else 0)
