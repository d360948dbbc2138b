#!/usr/bin/env python3
"""check_docs.py finds what it is meant to find: run on a small made-up tree with one
problem of each kind, it reports each, and on the same tree fixed it reports none."""
import os
import subprocess
import sys
import tempfile

CHECKER = os.path.join(os.path.dirname(os.path.abspath(__file__)), "check_docs.py")


def write(root, rel, text):
    path = os.path.join(root, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(text)


def tree(root, broken):
    write(root, "styles/alpha.json", "{}")
    write(root, "styles/beta.json", "{}")
    write(root, "docs/SPEC.md", "# Spec\n## §1 One\n### §4b Two\n")
    write(root, "docs/STYLE_FORMAT.md", "# Format\n## Presets\n| `alpha.json` | a |\n"
          + ("" if broken else "| `beta.json` | b |\n"))
    write(root, "docs/blender.md", "- **Style**: *Preset* (`alpha`"
          + ("" if broken else ", `beta`") + ")\n")
    write(root, "integrations/blender/primshade/__init__.py",
          '_FALLBACK_PRESETS = ("alpha", "beta")\n')
    write(root, "docs/MODEL.md", "# Model\n## Known answers\nSee [format](STYLE_FORMAT.md#"
          + ("missing-anchor" if broken else "presets") + ") and SPEC §"
          + ("9" if broken else "4b") + ".\n")
    write(root, "src/core/a.cpp", "// reads src/core/" + ("gone.cpp" if broken else "a.cpp") + "\nint x;\n")


def run(broken):
    with tempfile.TemporaryDirectory() as root:
        tree(root, broken)
        return subprocess.run([sys.executable, CHECKER, root], capture_output=True, text=True)


bad = run(True)
expected = ["missing anchor: STYLE_FORMAT.md#missing-anchor", "§9 is not a section of docs/SPEC.md",
            "does not exist: src/core/gone.cpp", "presets table does not list beta.json",
            "preset list does not name beta"]
missing = [e for e in expected if e not in bad.stdout]
good = run(False)
if bad.returncode != 1 or missing or good.returncode != 0:
    print("check_docs self-test failed:", bad.returncode, missing, good.returncode)
    print(bad.stdout, good.stdout)
    sys.exit(1)
print("check_docs self-test: 5 problems found in the broken tree, none in the fixed one")
