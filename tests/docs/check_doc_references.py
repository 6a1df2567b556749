#!/usr/bin/env python3
"""Checks that the documents the repository cites exist.

Usage: check_doc_references.py REPOSITORY_ROOT

Scans every tracked text file (git ls-files; without git, the tree minus .git and build*
folders) for references to Markdown documents, tokens such as docs/theory.md or
README.md, and fails (exit status 1, one line FILE:LINE: problem per finding) when

- the document exists neither relative to the repository root nor relative to the folder
  of the citing file;
- the reference uses a former name of one of the documents in docs/ (see FORMER_NAMES);
- "docs/theory.md section X" (or "section X of docs/theory.md") names a section X that has
  no numbered heading in docs/theory.md ("## 3. Gear meshes" defines section 3,
  "### 3.2 ..." section 3.2), or cites a bare number without the word "section";
- "docs/pitfalls.md #N" names a pitfall N that has no heading "## #N ..." there.

Prints "checked N references in M files" at the end. Standard library only.
"""

import os
import re
import subprocess
import sys

# Former names of the documents now in docs/, by stem; a citation by such a name is stale.
# (Kept as stems so that this file does not cite them itself.)
FORMER_NAMES = {
    "MODEL": "docs/theory.md",
    "PARAMETERS": "docs/parameters.md",
    "PITFALLS": "docs/pitfalls.md",
    "FINDINGS": "docs/findings.md",
    "STYLE": "docs/architecture.md",
    "PRODUCT": "README.md or docs/architecture.md",
}

# Markdown files that programs write into their output folders, not documents of the tree.
GENERATED = {"compare.md"}

NUM = r"\d+(?:\.\d+)*"
NUM_LIST = NUM + r"(?:\s*(?:-|\u2013|,|and|to)\s*" + NUM + r")*"

MD_TOKEN = re.compile(r"(?<![A-Za-z0-9_./-])([A-Za-z0-9_./-]*[A-Za-z0-9_-]\.md)(?![A-Za-z0-9_])")
URL = re.compile(r"[A-Za-z][A-Za-z0-9+.-]*://[^\s\"'<>)\]]*")
# Between a document name and the word "section": closing quotes or brackets, white space
# and comment markers of a continued line (//, ///, #, *, <!--).
GAP = r"[`'\")\]]?[ \t]*(?:\n[ \t]*(?://+|#+|\*|<!--)?[ \t]*)?"
THEORY_SECTION_AFTER = re.compile(
    r"docs/theory\.md" + GAP + r"(?:sections?|\u00a7)[ \t]*(" + NUM_LIST + r")")
THEORY_SECTION_BEFORE = re.compile(
    r"\bsections?[ \t]+(" + NUM_LIST + r")[ \t]+of[ \t]+`?docs/theory\.md")
THEORY_BARE_NUMBER = re.compile(r"docs/theory\.md`?[ \t]+(\d+(?:\.\d+)*)(?![A-Za-z0-9_])")
PITFALL_REF = re.compile(r"docs/pitfalls\.md`?[ \t]*((?:#\d+(?:[ \t]*(?:,|and|-)[ \t]*)?)+)")
FORMER_BARE = re.compile(r"\b(" + "|".join(FORMER_NAMES) + r")[ \t]+#\d+")

THEORY_HEADING = re.compile(r"^#{2,6}[ \t]+(\d+(?:\.\d+)*)\.?[ \t]", re.MULTILINE)
PITFALL_HEADING = re.compile(r"^#{2,6}[ \t]+#(\d+)\b", re.MULTILINE)


def tracked_files(root):
    """Paths relative to root: git ls-files, or a walk of the tree without git."""
    try:
        out = subprocess.run(["git", "-C", root, "ls-files", "-z"], capture_output=True,
                             check=True)
        files = [f for f in out.stdout.decode("utf-8", "replace").split("\0") if f]
        if files:
            return files
    except (OSError, subprocess.CalledProcessError):
        pass
    files = []
    for folder, dirs, names in os.walk(root):
        dirs[:] = sorted(d for d in dirs if d != ".git" and not d.startswith("build"))
        for name in sorted(names):
            files.append(os.path.relpath(os.path.join(folder, name), root))
    return files


def read_text(path):
    """The file's text, or None for a binary or unreadable file."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError:
        return None
    if b"\0" in data:
        return None
    return data.decode("utf-8", "replace")


def expand(numbers):
    """Section numbers of a list like "1-4", "3.1-3.2" or "2, 5": the ends of every range,
    and every section in between for a range of whole sections."""
    parts = re.split(r"\s*(?:,|and)\s*", numbers.strip())
    out = []
    for part in parts:
        ends = re.split(r"\s*(?:-|\u2013|to)\s*", part)
        if len(ends) == 2 and ends[0].isdigit() and ends[1].isdigit():
            lo, hi = int(ends[0]), int(ends[1])
            out.extend(str(k) for k in range(lo, hi + 1))
        else:
            out.extend(e for e in ends if e)
    return out


def line_of(text, offset):
    return text.count("\n", 0, offset) + 1


def headings(root, rel, pattern):
    text = read_text(os.path.join(root, rel))
    return set(pattern.findall(text)) if text is not None else set()


def main(argv):
    if len(argv) != 2:
        print("usage: check_doc_references.py REPOSITORY_ROOT", file=sys.stderr)
        return 2
    root = os.path.abspath(argv[1])
    sections = headings(root, "docs/theory.md", THEORY_HEADING)
    pitfalls = headings(root, "docs/pitfalls.md", PITFALL_HEADING)
    former = {stem + ".md": target for stem, target in FORMER_NAMES.items()}

    problems = []
    references = 0
    scanned = 0
    for rel in tracked_files(root):
        text = read_text(os.path.join(root, rel))
        if text is None:
            continue
        scanned += 1
        folder = os.path.dirname(rel)
        # URLs point outside the tree; blank them out, keeping offsets.
        text = URL.sub(lambda m: " " * len(m.group(0)), text)

        for m in MD_TOKEN.finditer(text):
            token = m.group(1)
            references += 1
            where = "%s:%d" % (rel, line_of(text, m.start(1)))
            name = os.path.basename(token)
            if name in former:
                problems.append("%s: %s is a former name: cite %s" % (where, token, former[name]))
                continue
            if name in GENERATED:
                continue
            if token.startswith("/"):
                problems.append("%s: %s: cite documents by a path inside the repository"
                                % (where, token))
                continue
            candidates = [os.path.join(root, token), os.path.join(root, folder, token)]
            if not any(os.path.isfile(os.path.normpath(c)) for c in candidates):
                problems.append("%s: missing %s" % (where, token))

        for m in FORMER_BARE.finditer(text):
            references += 1
            problems.append("%s:%d: %s is a former name: cite %s"
                            % (rel, line_of(text, m.start()), m.group(0),
                               FORMER_NAMES[m.group(1)]))

        for pattern in (THEORY_SECTION_AFTER, THEORY_SECTION_BEFORE):
            for m in pattern.finditer(text):
                for sec in expand(m.group(1)):
                    if sec not in sections:
                        problems.append("%s:%d: missing docs/theory.md section %s"
                                        % (rel, line_of(text, m.start(1)), sec))
        for m in THEORY_BARE_NUMBER.finditer(text):
            problems.append("%s:%d: write docs/theory.md section %s, not docs/theory.md %s"
                            % (rel, line_of(text, m.start(1)), m.group(1), m.group(1)))

        for m in PITFALL_REF.finditer(text):
            for number in re.findall(r"#(\d+)", m.group(1)):
                if number not in pitfalls:
                    problems.append("%s:%d: missing docs/pitfalls.md #%s"
                                    % (rel, line_of(text, m.start(1)), number))

    for p in problems:
        print(p)
    print("checked %d references in %d files" % (references, scanned))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
