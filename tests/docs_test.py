#!/usr/bin/env python3
"""The repository's documents hold together.

Usage: docs_test.py SOURCE_DIR CASE [WMSIM]

CASE citations: every "docs/thesis.md §N" cited in the sources, tests, scripts, scenarios and docs
names a section of docs/thesis.md, and nothing cites a file outside the repository (SPEC.md).
CASE links: every relative Markdown link of README.md and docs/*.md reaches a file that exists.
CASE units: scripts/study-doc.sh's quantity_unit gives each quantity the unit eval/samples.cpp's
quantity_unit gives it.
CASE cli: docs/cli.md has a section for every command `WMSIM help` lists, with the same synopsis
(whitespace aside), and no synopsis the program does not print.
"""
import os
import re
import sys

source, case = sys.argv[1:3]
problems = []


def files(exts):
    for top in os.listdir(source):
        if top.startswith(".") or top.startswith("build") or top == "node_modules":
            continue
        base = os.path.join(source, top)
        if os.path.isfile(base):
            if base.endswith(exts):
                yield base
            continue
        for dirpath, dirs, names in os.walk(base):
            dirs[:] = [d for d in dirs if d != "node_modules" and not d.startswith("build")]
            for n in names:
                if n.endswith(exts):
                    yield os.path.join(dirpath, n)


if case == "citations":
    thesis = open(os.path.join(source, "docs", "thesis.md"), encoding="utf-8").read()
    sections = set(re.findall(r"^#+ (\d+(?:\.\d+)?)\.? ", thesis, re.M))
    cite = re.compile(r"thesis\.md §(\d+(?:\.\d+)?)(?:-§(\d+(?:\.\d+)?))?")
    count = 0
    for path in files((".cpp", ".hpp", ".py", ".sh", ".yaml", ".md", ".txt", ".gp")):
        text = open(path, encoding="utf-8", errors="replace").read()
        rel = os.path.relpath(path, source)
        for m in cite.finditer(text):
            for sec in filter(None, m.groups()):
                count += 1
                if sec not in sections:
                    problems.append(f"{rel}: cites docs/thesis.md §{sec}; its sections are {sorted(sections)}")
        if rel != "tests/docs_test.py" and re.search(r"\bSPEC(\.md)?\b", text):
            problems.append(f"{rel}: cites SPEC.md, which is not in the repository; cite docs/thesis.md")
    print(f"{count} citations of docs/thesis.md checked against its {len(sections)} sections")
elif case == "links":
    link = re.compile(r"\]\(([^)#\s]+)(#[^)]*)?\)")
    count = 0
    docs = [os.path.join(source, "README.md")] + [os.path.join(source, "docs", n) for n in
                                                  sorted(os.listdir(os.path.join(source, "docs"))) if n.endswith(".md")]
    for path in docs:
        text = open(path, encoding="utf-8").read()
        for m in link.finditer(text):
            target = m.group(1)
            if re.match(r"[a-z]+:", target):
                continue  # a URL
            count += 1
            if not os.path.exists(os.path.join(os.path.dirname(path), target)):
                problems.append(f"{os.path.relpath(path, source)}: links {target}, which does not exist")
    print(f"{count} relative links checked")
elif case == "units":
    cpp = open(os.path.join(source, "eval", "samples.cpp"), encoding="utf-8").read()
    body = cpp[cpp.index("std::string_view quantity_unit(Quantity q) {"):]
    body = body[:body.index("\n}\n")]
    program, pending = {}, []
    for m in re.finditer(r"case Quantity::(\w+):|return \"([^\"]*)\";", body):
        if m.group(1):
            pending.append(m.group(1))
        else:
            for q in pending:
                program[q] = m.group(2)
            pending = []
    sh = open(os.path.join(source, "scripts", "study-doc.sh"), encoding="utf-8").read()
    sh = sh[sh.index("quantity_unit() {"):]
    sh = sh[:sh.index("esac")]
    script = dict(re.findall(r"^\s*([\w]+)\) echo \"([^\"]*)\" ;;", sh, re.M))
    default = re.search(r"^\s*\*\) echo \"([^\"]*)\" ;;", sh, re.M).group(1)
    for q, unit in sorted(program.items()):
        if script.get(q, default) != unit:
            problems.append(f"scripts/study-doc.sh: quantity_unit {q} gives {script.get(q, default)}; "
                            f"eval/samples.cpp gives {unit}")
    print(f"{len(program)} quantities' units checked")
elif case == "cli":
    import subprocess
    text = subprocess.run([sys.argv[3], "help"], capture_output=True, text=True, check=True).stdout
    # A command of the help: a line indented by 2; its synopsis goes on over the lines indented by 6
    # that open an option group ("[" or "(").
    printed = set()
    synopsis = None  # the command's synopsis so far, while it goes on
    for line in text.split("\n") + [""]:
        if synopsis is not None and line.startswith("      ") and line.strip()[:1] in ("[", "("):
            synopsis.append(line.strip())
            continue
        if synopsis is not None:
            printed.add(" ".join(("wmsim " + " ".join(synopsis)).split()))
            synopsis = None
        # A command: indented by 2 and named in lower case (the help's option notes start with "-").
        if re.match(r"^  [a-z]", line):
            synopsis = [line.strip()]
    cli = open(os.path.join(source, "docs", "cli.md"), encoding="utf-8").read()
    documented = set()
    for m in re.finditer(r"^## wmsim .*\n\n```\n(wmsim [^\n]*)\n```", cli, re.M):
        documented.add(" ".join(m.group(1).split()))
    for p in sorted(printed - documented):
        problems.append(f"docs/cli.md: no section with the synopsis `wmsim help` prints: {p}")
    for d in sorted(documented - printed - {"wmsim --version"}):
        problems.append(f"docs/cli.md: synopsis {d} is not one `wmsim help` prints")
    print(f"{len(printed)} synopses of `wmsim help` checked against docs/cli.md's {len(documented)}")
else:
    sys.exit(f"docs_test.py: unknown case {case}")

if problems:
    print("\n".join(problems), file=sys.stderr)
    sys.exit(1)
