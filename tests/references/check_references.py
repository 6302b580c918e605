#!/usr/bin/env python3
"""Every reference in the repository resolves inside the repository (docs/building.md#references).

Reads the files git tracks (or every file under ROOT when it is not a git checkout) and reports:
  - a path `docs/<page>.md` or `docs/<page>.md#anchor` named anywhere (code comments, YAML,
    scripts, Markdown) whose page, or heading anchor on that page, does not exist;
  - a relative Markdown link `[text](target)` or `[text](target#anchor)` that does not resolve
    from the page holding it (and `(#anchor)` within the page);
  - a section sign followed by a digit ("see 3.4" with the sign): such numbers point into notes
    that are not part of the repository; cite `docs/<page>.md#anchor` or the paper's section and
    equation (roman-numeral sections of other papers stay allowed);
  - the names of notes that live outside the repository.

  python3 tests/references/check_references.py [ROOT]     default: the repository
  python3 tests/references/check_references.py --self-test

Anchors follow GitHub's rule: the heading's text, lower-cased, with every character other than
letters, digits, spaces, '-' and '_' removed and spaces turned into '-'; a repeated heading gets
'-1', '-2', ... Explicit `<a id="...">` / `<a name="...">` anchors count too.
"""
import os
import re
import subprocess
import sys
import tempfile

# Notes the project was written from, which a clone does not have.
OUTSIDE_NAMES = ("idto-method.md", "hlip-reference.md", "paper-config.yaml", "simulator-notes.md",
                 "slurm-notes.md", "style.md", "../shared/", "/work/shared")
# Inputs for programs, not prose: fuzz corpora, vendored bundles, images.
SKIPPED_PREFIXES = ("tests/fuzz/corpus/", "tools/report/node_modules/",
                    "tests/references/check_references.py")  # this file names what it rejects
TEXT_SUFFIXES = (".hpp", ".hxx", ".cpp", ".h", ".md", ".yaml", ".yml", ".txt", ".cmake", ".sh",
                 ".py", ".js", ".ts", ".css", ".html", ".json", ".urdf", ".in", ".dict", "")

SECTION_NUMBER = re.compile("\u00a7 ?[0-9]")
DOCS_PATH = re.compile(r"(?<![\w./-])((?:\.\./)*docs/[\w./-]*?\.md)(#[\w-]+)?")
MARKDOWN_LINK = re.compile(r"\[[^\]]*\]\(([^()\s]+)\)")
HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
HTML_ANCHOR = re.compile(r"<a\s+(?:id|name)=\"([^\"]+)\"")
FENCE = re.compile(r"^\s*(```|~~~)")


def slug(text):
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)  # a link in a heading: its text
    text = text.lower()
    text = "".join(c for c in text if c.isalnum() or c in " -_")
    return text.replace(" ", "-")


def anchors_of(path):
    found, seen, fenced = set(), {}, False
    with open(path, encoding="utf-8") as f:
        for line in f:
            if FENCE.match(line):
                fenced = not fenced
                continue
            if fenced:
                continue
            found.update(HTML_ANCHOR.findall(line))
            m = HEADING.match(line)
            if m:
                base = slug(m.group(2))
                n = seen.get(base, 0)
                seen[base] = n + 1
                found.add(base if n == 0 else f"{base}-{n}")
    return found


def tracked_files(root):
    try:
        out = subprocess.run(["git", "-C", root, "ls-files", "-z"], check=True, capture_output=True)
        names = [n for n in out.stdout.decode().split("\0") if n]
    except (OSError, subprocess.CalledProcessError):
        names = [os.path.relpath(os.path.join(d, f), root)
                 for d, _, files in os.walk(root) if "/." not in d for f in files]
    return sorted(n for n in names
                  if not n.startswith(SKIPPED_PREFIXES) and os.path.splitext(n)[1] in TEXT_SUFFIXES
                  and os.path.isfile(os.path.join(root, n)))


def check(root):
    problems, anchor_cache = [], {}

    def anchors(path):
        if path not in anchor_cache:
            anchor_cache[path] = anchors_of(path)
        return anchor_cache[path]

    def resolve(where, target_path, anchor, base_dir):
        target = os.path.normpath(os.path.join(base_dir, target_path)) if target_path else where
        if not os.path.exists(target):
            return f"{os.path.relpath(target, root)} does not exist"
        if anchor and target.endswith(".md") and os.path.isfile(target) and anchor not in anchors(target):
            return f"{os.path.relpath(target, root)} has no heading #{anchor}"
        return None

    for name in tracked_files(root):
        path = os.path.join(root, name)
        try:
            with open(path, encoding="utf-8") as f:
                lines = f.read().split("\n")
        except UnicodeDecodeError:
            continue
        is_markdown = name.endswith(".md")
        fenced = False
        for number, line in enumerate(lines, 1):
            where = f"{name}:{number}"
            if SECTION_NUMBER.search(line):
                problems.append(f"{where}: a numbered section sign points outside the repository: "
                                f"cite docs/<page>.md#anchor or the paper's section and equation")
            for outside in OUTSIDE_NAMES:
                if outside in line:
                    problems.append(f"{where}: '{outside}' is not part of the repository")
            for m in DOCS_PATH.finditer(line):
                # docs/... is relative to the repository root, unless a Markdown page writes ../docs/
                base = os.path.dirname(path) if m.group(1).startswith("..") else root
                error = resolve(path, m.group(1), (m.group(2) or "")[1:], base)
                if error:
                    problems.append(f"{where}: {m.group(0)}: {error}")
            if is_markdown:
                if FENCE.match(line):
                    fenced = not fenced
                if fenced:
                    continue
                for m in MARKDOWN_LINK.finditer(line):
                    target = m.group(1)
                    if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # http:, mailto:, ...
                        continue
                    target_path, _, anchor = target.partition("#")
                    error = resolve(path, target_path, anchor, os.path.dirname(path))
                    if error:
                        problems.append(f"{where}: link ({target}): {error}")
    return problems


def self_test():
    """The check finds each planted problem and passes the clean tree."""
    sign = "\u00a7"
    pages = {
        "docs/good.md": "# Good page\n\n## Trust-region method\n\n## Trust-region method\n\n"
                        "See [the other](other.md#the-step) and [here](#trust-region-method-1).\n"
                        "```\n# not a heading\n```\n",
        "docs/other.md": "# Other\n\n### The `step`\n\n<a id=\"explicit\"></a>\n",
        "include/a.hpp": "// docs/good.md#trust-region-method and docs/other.md#explicit\n"
                         "// Carpentier & Mansard, " + sign + "IV\n",
    }
    planted = {
        "include/b.hpp": ("// docs/good.md#dogleg", "has no heading #dogleg"),
        "include/c.hpp": ("// docs/missing.md", "docs/missing.md does not exist"),
        "include/d.hpp": ("// see " + sign + "3.4", "numbered section sign"),
        "include/e.hpp": ("// hlip-reference.md", "'hlip-reference.md' is not part"),
        "docs/f.md": ("[x](good.md#not-a-heading)", "has no heading #not-a-heading"),
        "docs/g.md": ("[x](#not-here)", "has no heading #not-here"),
        "docs/h.md": ("[x](nowhere/page.md)", "does not exist"),
        "docs/i.md": ("```\n# not a heading\n```\n[x](#not-a-heading)", "has no heading #not-a-heading"),
    }
    failures = []
    with tempfile.TemporaryDirectory() as root:
        def write(rel, text):
            os.makedirs(os.path.dirname(os.path.join(root, rel)), exist_ok=True)
            with open(os.path.join(root, rel), "w", encoding="utf-8") as f:
                f.write(text)
        for rel, text in pages.items():
            write(rel, text)
        clean = check(root)
        if clean:
            failures.append(f"clean tree reported: {clean}")
        for rel, (text, expected) in planted.items():
            write(rel, text + "\n")
            found = check(root)
            if not any(rel in p and expected in p for p in found):
                failures.append(f"{rel}: expected a report containing '{expected}', got {found}")
            os.remove(os.path.join(root, rel))
    for f in failures:
        print(f"references self-test: {f}")
    print(f"references self-test: {'FAILED' if failures else 'ok'} ({len(planted)} planted problems)")
    return 1 if failures else 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    root = os.path.abspath(argv[1] if len(argv) > 1 else
                           os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
    problems = check(root)
    for p in problems:
        print(f"references: {p}")
    print(f"references: {len(problems)} unresolved reference(s) in {len(tracked_files(root))} files")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
