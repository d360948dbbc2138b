#!/usr/bin/env python3
"""The documents stand on their own: every link, anchor, SPEC section, repository path and
preset they name exists.

    check_docs.py SOURCE_DIR [CHECK ...]

CHECKs: links (relative Markdown links and their #anchors), spec ("SPEC §N" in docs and
code names a section of docs/SPEC.md), paths (repository paths named in docs and code
comments exist), presets (the preset lists of the docs name every file of styles/).
Without a CHECK, all. Prints one line per problem and exits 1 when there is any."""
import os
import re
import sys
import unicodedata

ROOT = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else ".")
CHECKS = sys.argv[2:] or ["links", "spec", "paths", "presets"]

SKIP_DIRS = {".git", "node_modules", "__pycache__", ".cache"}
CODE_EXT = (".cpp", ".hpp", ".h", ".glsl", ".py", ".pyi", ".sh", ".cmake", ".txt", ".json")
# Top-level folders whose paths documents and comments may name.
TOP = ("src", "include", "apps", "tests", "docs", "scripts", "python", "styles", "bench",
       "examples", "integrations", "fuzz", "cmake", ".ci", "tools")


def repo_files():
    for base, dirs, files in os.walk(ROOT):
        dirs[:] = [d for d in dirs if d not in SKIP_DIRS and not d.startswith("build")
                   and not (base == ROOT and d in ("out", "install"))]
        for f in files:
            yield os.path.relpath(os.path.join(base, f), ROOT)


FILES = sorted(repo_files())
MARKDOWN = [f for f in FILES if f.endswith(".md")]
CODE = [f for f in FILES if f.endswith(CODE_EXT) or os.path.basename(f) == "CMakeLists.txt"]
problems = []


def read(rel):
    with open(os.path.join(ROOT, rel), encoding="utf-8", errors="replace") as fh:
        return fh.read()


def without_code_blocks(text):
    return re.sub(r"```.*?```", lambda m: "\n" * m.group(0).count("\n"), text, flags=re.S)


def slug(heading):
    """GitHub's anchor for a heading: lower case, punctuation dropped, spaces to '-'."""
    h = re.sub(r"<[^>]+>", "", heading).strip().lower()
    h = re.sub(r"[`*_]", "", h)
    out = []
    for ch in h:
        cat = unicodedata.category(ch)
        if ch in "- " or cat[0] in "LN":
            out.append("-" if ch == " " else ch)
    return "".join(out)


def anchors_of(rel):
    seen = {}
    result = set()
    for line in without_code_blocks(read(rel)).splitlines():
        m = re.match(r"^(#{1,6})\s+(.*?)\s*#*\s*$", line)
        if not m:
            continue
        s = slug(m.group(2))
        n = seen.get(s, 0)
        seen[s] = n + 1
        result.add(s if n == 0 else f"{s}-{n}")
    for m in re.finditer(r'<a\s+(?:name|id)="([^"]+)"', read(rel)):
        result.add(m.group(1))
    return result


def check_links():
    cache = {}
    for md in MARKDOWN:
        text = without_code_blocks(read(md))
        text = re.sub(r"`[^`\n]*`", "", text)
        for lineno, line in enumerate(text.splitlines(), 1):
            for m in re.finditer(r"\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)", line):
                target = m.group(1)
                if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # http:, https:, mailto:
                    continue
                path, _, anchor = target.partition("#")
                dest = os.path.normpath(os.path.join(os.path.dirname(md), path)) if path else md
                if dest.startswith(".."):
                    problems.append(f"{md}:{lineno}: link leaves the repository: {target}")
                    continue
                if not os.path.exists(os.path.join(ROOT, dest)):
                    problems.append(f"{md}:{lineno}: link to a missing file: {target}")
                    continue
                if anchor and dest.endswith(".md"):
                    if dest not in cache:
                        cache[dest] = anchors_of(dest)
                    if anchor not in cache[dest]:
                        problems.append(f"{md}:{lineno}: link to a missing anchor: {target}")


def spec_sections():
    sections = set()
    for line in read("docs/SPEC.md").splitlines():
        m = re.match(r"^#{2,3} §(\d+[a-z]?)\b", line)
        if m:
            sections.add(m.group(1))
    return sections


def check_spec():
    if not os.path.exists(os.path.join(ROOT, "docs/SPEC.md")):
        problems.append("docs/SPEC.md is missing: every \"SPEC §N\" needs it")
        return
    sections = spec_sections()
    for rel in MARKDOWN + CODE:
        if rel == "docs/SPEC.md":
            continue
        for lineno, line in enumerate(read(rel).splitlines(), 1):
            for m in re.finditer(r"SPEC(?:_NOTES)?\s*(?:§|section\s*)(\d+[a-z]?)", line):
                if m.group(0).startswith("SPEC_NOTES"):
                    continue
                if m.group(1) not in sections:
                    problems.append(f"{rel}:{lineno}: SPEC §{m.group(1)} is not a section of docs/SPEC.md")
    for rel in MARKDOWN:
        if "shared/" in read(rel) and re.search(r"\.\./shared/|/work/shared", read(rel)):
            problems.append(f"{rel}: names the brief's shared/ folder, which users do not have")


PATH_RE = re.compile(r"(?<![\w./-])((?:%s)/[A-Za-z0-9_./+-]*[A-Za-z0-9_])" % "|".join(re.escape(t) for t in TOP))


def comment_text(rel, text):
    """The comments of a source file (what a reader takes as documentation)."""
    if rel.endswith((".py", ".pyi", ".sh", ".cmake", ".txt")) or os.path.basename(rel) == "CMakeLists.txt":
        if rel.endswith((".py", ".pyi")):
            # comments and docstrings
            parts = re.findall(r"#[^\n]*", text) + re.findall(r'"""(.*?)"""', text, re.S)
            return "\n".join(parts)
        return "\n".join(re.findall(r"#[^\n]*", text))
    if rel.endswith(".json"):
        return ""
    return "\n".join(re.findall(r"//[^\n]*", text) + re.findall(r"/\*.*?\*/", text, re.S))


def path_exists(p):
    p = p.rstrip(".")
    p = re.sub(r":\d+(-\d+)?$", "", p)
    if any(ch in p for ch in "*<>{}#$"):
        return True  # a pattern or placeholder, not a path
    full = os.path.join(ROOT, p)
    if os.path.exists(full):
        return True
    # "src/cpu/shade" (a stem), "tests/cli/cli_test.cpp:42"
    return any(f == p or f.startswith(p + ".") or f.startswith(p + "/") for f in FILES)


def check_paths():
    for rel in MARKDOWN + CODE:
        text = read(rel)
        body = without_code_blocks(text) if rel.endswith(".md") else comment_text(rel, text)
        for lineno, line in enumerate(body.splitlines(), 1):
            for m in PATH_RE.finditer(line):
                p = m.group(1)
                after = line[m.end():m.end() + 2]
                if "/" not in p.rstrip("/") or (after[:1] and after[:1] in "*<{#$") or after == "-*":
                    continue  # a pattern (assimp-*, layer<i>.u.pfm), not a path
                if re.search(r"(^|/)[A-Z][A-Z_]+(\.|/|$)", p):
                    continue  # a placeholder (NAME.png)
                if not path_exists(p) and not path_exists(os.path.join(os.path.dirname(rel), p)):
                    problems.append(f"{rel}: names a path that does not exist: {p}")


def check_presets():
    presets = sorted(os.path.splitext(f)[0] for f in os.listdir(os.path.join(ROOT, "styles")) if f.endswith(".json"))
    fmt = read("docs/STYLE_FORMAT.md")
    table = fmt.split("## Presets", 1)[1] if "## Presets" in fmt else ""
    for p in presets:
        if f"`{p}.json`" not in table:
            problems.append(f"docs/STYLE_FORMAT.md: the presets table does not list {p}.json")
    blender = read("docs/blender.md")
    m = re.search(r"\*Preset\*.*?(?=\n- |\n\n|\n?\Z)", blender, re.S)
    line = m.group(0) if m else ""
    addon = read("integrations/blender/primshade/__init__.py")
    fallback = re.search(r"_FALLBACK_PRESETS = \((.*?)\)", addon, re.S)
    for p in presets:
        if f"`{p}`" not in line:
            problems.append(f"docs/blender.md: the add-on's preset list does not name {p}")
        if not fallback or f'"{p}"' not in fallback.group(1):
            problems.append(f"integrations/blender/primshade/__init__.py: _FALLBACK_PRESETS lacks {p}")


for check in CHECKS:
    {"links": check_links, "spec": check_spec, "paths": check_paths, "presets": check_presets}[check]()

for p in sorted(set(problems)):
    print(p)
print(f"check_docs: {len(MARKDOWN)} documents, {len(CODE)} sources, {len(set(problems))} problems")
sys.exit(1 if problems else 0)
