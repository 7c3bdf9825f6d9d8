#!/usr/bin/env python3
"""Every citation of the behaviour reference points at something it defines.

The help, the headers, the classes and the tests cite the pages in docs/ as
`docs/pmpd-behaviour.md §step` (a page, then one or more `§anchor`s) and name pmpd's
quirks by code (`Q-A3`). A page defines an anchor with `<a id="name"></a>`. This fails
when any file of the repository
  - cites a page of docs/ that does not exist, or an anchor that page does not define,
  - cites a bare `§anchor` no page of docs/ defines,
  - names a quirk code (Q-<letter><number>) no page of docs/ defines,
  - cites the internal notes the docs replace (their name, or "spec §n", "spec S<n>").
usage: check_citations.py [ROOT]   (default: this repository)
       check_citations.py --self-test   (the checker finds planted faults)"""
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.abspath(__file__)
SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(HERE)))

ANCHOR_DEF = re.compile(r'<a id="([^"]+)"></a>')
ANCHOR = r"§([A-Za-z0-9](?:[\w-]*[A-Za-z0-9])?)"
# a page, then its anchors: "docs/a.md §x", "a.md §x, §y and §z", "a.md §x/§y"
PAGE_CITATION = re.compile(r"(?:docs/)?([\w-]+\.md)((?:\s*(?:,|/|and|or)?\s*" + ANCHOR + r")+)")
PAGE_MENTION = re.compile(r"\bdocs/([\w-]+\.md)")
BARE_ANCHOR = re.compile(ANCHOR)
QUIRK = re.compile(r"\bQ-[A-Z][0-9]+\b")
# the internal notes: by name, and their numbered sections and scenarios
RETIRED = [re.compile("pmpd" + "-spec"), re.compile(r"\b[Ss]pec(?:'s)?\s+(?:§|S[0-9]|scenarios?\b)")]


def repository_files(root):
    try:
        out = subprocess.run(["git", "-C", root, "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                             capture_output=True, check=True).stdout.decode()
        return sorted(f for f in out.split("\0") if f and os.path.isfile(os.path.join(root, f)))
    except (OSError, subprocess.CalledProcessError):
        files = []
        for folder, dirs, names in os.walk(root):
            dirs[:] = [d for d in dirs if not d.startswith(".") and not d.startswith("build")]
            files += [os.path.relpath(os.path.join(folder, n), root) for n in names]
        return sorted(files)


def read_text(path):
    with open(path, "rb") as f:
        data = f.read()
    if b"\0" in data:
        return None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return None


def check(root):
    """The faults found under root, as 'file:line: message' strings."""
    docs = os.path.join(root, "docs")
    pages = {}
    for name in sorted(os.listdir(docs)) if os.path.isdir(docs) else []:
        if name.endswith(".md"):
            pages[name] = set(ANCHOR_DEF.findall(read_text(os.path.join(docs, name)) or ""))
    defined = set().union(*pages.values()) if pages else set()
    faults = []
    for rel in repository_files(root):
        path = os.path.join(root, rel)
        if os.path.abspath(path) == HERE:
            continue
        text = read_text(path)
        if text is None:
            continue
        own_page = os.path.basename(rel) if os.path.dirname(rel) == "docs" else None
        for number, line in enumerate(text.splitlines(), 1):
            where = "%s:%d" % (rel, number)
            for retired in RETIRED:
                if retired.search(line):
                    faults.append("%s: cites the internal notes (%r); cite docs/ instead" % (where, retired.search(line).group(0)))
            covered = []
            for m in PAGE_CITATION.finditer(line):
                page = m.group(1)
                if page not in pages:
                    continue  # another markdown file (README.md ...); a docs/ page is checked below
                covered.append(m.span())
                for anchor in BARE_ANCHOR.findall(m.group(2)):
                    if anchor not in pages[page]:
                        faults.append("%s: docs/%s has no section §%s" % (where, page, anchor))
            for m in PAGE_MENTION.finditer(line):
                if m.group(1) not in pages:
                    faults.append("%s: docs/%s does not exist" % (where, m.group(1)))
            for m in BARE_ANCHOR.finditer(line):
                if any(a <= m.start() < b for a, b in covered):
                    continue
                scope = pages.get(own_page, defined) if own_page else defined
                if m.group(1) not in scope:
                    faults.append("%s: no page of docs/ defines §%s" % (where, m.group(1)))
            for code in QUIRK.findall(line):
                if code not in defined:
                    faults.append("%s: quirk %s is not defined in docs/" % (where, code))
    return faults


def self_test():
    """Plants one fault of each kind in a scratch tree and checks each is reported."""
    root = tempfile.mkdtemp(prefix="mss-citations-")
    os.makedirs(os.path.join(root, "docs"))
    files = {
        "docs/ref.md": '<a id="step"></a>\n## Step\n<a id="Q-A1"></a>\nSee §step and other.md §x.\n',
        "docs/other.md": '<a id="x"></a>\n',
        "good.txt": "docs/ref.md §step, §Q-A1 and Q-A1; other.md §x; README.md; §x\n",
        "bad.txt": "\n".join([
            "docs/ref.md §nowhere",         # 1: undefined anchor of an existing page
            "docs/missing.md §step",        # 2: a page that does not exist
            "as §lost says",                # 3: a bare anchor nobody defines
            "quirk Q-C9",                   # 4: an undefined quirk code
            "pmpd" + "-spec §1.4",          # 5: the internal notes by name (and §1 undefined)
            "the spec's S3 formula",        # 6: their scenario numbering
        ]) + "\n",
    }
    for rel, text in files.items():
        with open(os.path.join(root, rel), "w") as f:
            f.write(text)
    faults = check(root)
    bad_lines = {int(f.split(":")[1]) for f in faults if f.startswith("bad.txt:")}
    ok = not any(f.startswith(("good.txt:", "docs/")) for f in faults) and bad_lines == {1, 2, 3, 4, 5, 6}
    for f in faults:
        print("  planted:", f)
    print("ok: every planted fault is found, and nothing else" if ok else "FAIL: the checker missed or invented faults")
    return 0 if ok else 1


def main():
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    root = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else SOURCE
    faults = check(root)
    for f in faults:
        print(f)
    if faults:
        print("FAIL: %d citation(s) of docs/ point at nothing (see tests/docs/check_citations.py)" % len(faults))
        return 1
    print("ok: every citation of docs/ and every quirk code is defined there")
    return 0


if __name__ == "__main__":
    sys.exit(main())
