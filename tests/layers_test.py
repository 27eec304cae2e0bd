#!/usr/bin/env python3
"""The layer order of CMakeLists.txt, held by every #include of the sources and tests.

Usage: layers_test.py SOURCE_DIR

WMSIM_LAYERS lists the library's layers in dependency order: a file of a layer may include its
own layer's headers and those of layers before it, never one after it. The public interface,
wmsim/, may include only wmsim/ and the layers it is allowed (PUBLIC_MAY below). A test file
under tests/LAYER/ is held to LAYER's order (it may also use tests/ support headers and the
program's own layer, sim, when it runs the program), and python/ (the module) may use every
layer. A header that does not exist is reported too: an include that resolves nowhere.
"""
import os
import re
import sys

source = sys.argv[1]
cmake = open(os.path.join(source, "CMakeLists.txt"), encoding="utf-8").read()
m = re.search(r"set\(WMSIM_LAYERS ([^)]*)\)", cmake)
if not m:
    sys.exit("CMakeLists.txt: no set(WMSIM_LAYERS ...)")
layers = m.group(1).split()
rank = {name: i for i, name in enumerate(layers)}
# What the public interface (wmsim/) may include besides itself: nothing of the internals.
PUBLIC_MAY = set()

include = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
problems = []
checked = 0


def allowed(folder, target, test):
    if target == folder:
        return True
    if folder == "wmsim":
        return target in PUBLIC_MAY
    if target == "wmsim":
        return True  # the public interface is below every layer that implements it
    if folder == "python":
        return target in rank
    if target not in rank:
        return True  # not a layer (a test's support header, a generated file)
    if test and target == "sim":
        return True  # end-to-end tests drive the program's own layer
    return folder in rank and rank[target] <= rank[folder]


for top in layers + ["wmsim", "python", "tests", "bench", "fuzz"]:
    base = os.path.join(source, top)
    if not os.path.isdir(base):
        continue
    for dirpath, _, files in os.walk(base):
        rel = os.path.relpath(dirpath, source).split(os.sep)
        if "node_modules" in rel:
            continue
        for name in files:
            if not name.endswith((".cpp", ".hpp", ".h", ".cc")):
                continue
            path = os.path.join(dirpath, name)
            text = open(path, encoding="utf-8", errors="replace").read()
            test = top == "tests"
            folder = rel[1] if test and len(rel) > 1 else top
            if top in ("bench", "fuzz"):
                folder = "sim"  # they may use the whole library
            for target_path in include.findall(text):
                target = target_path.split("/")[0]
                checked += 1
                resolved = os.path.join(source, target_path)
                if "/" in target_path and not os.path.exists(resolved) and not os.path.exists(os.path.join(dirpath, target_path)):
                    if not target_path.startswith("sim/build_info"):
                        problems.append(f"{os.path.relpath(path, source)}: includes {target_path}, which does not exist")
                if "/" in target_path and not allowed(folder, target, test):
                    problems.append(f"{os.path.relpath(path, source)}: {folder} includes {target_path}, "
                                    f"but {target} comes after {folder} in WMSIM_LAYERS ({' '.join(layers)})")

# The README's Layout table: a row for every folder of the repository, and for each source folder
# the folders of ours it names under "depends on" exactly those its files include.
readme = open(os.path.join(source, "README.md"), encoding="utf-8").read()
table = readme[readme.index("## Layout"):]
table = table[:table.index("\n## ", 4)] if "\n## " in table[4:] else table
rows = {}
for line in table.split("\n"):
    m = re.match(r"\| `([\w-]+)/` \|.*\|\s*([^|]*?)\s*\|$", line)
    if m:
        rows[m.group(1)] = m.group(2)
ours = layers + ["wmsim", "python"]
for top in sorted(os.listdir(source)):
    if os.path.isdir(os.path.join(source, top)) and not top.startswith((".", "build", "out")) and top not in rows:
        problems.append(f"README.md, Layout: no row for the folder {top}/")
top_include = re.compile(r'^\s*#\s*include\s+"([^"/]+)/', re.M)
for folder in ours:
    base = os.path.join(source, folder)
    if not os.path.isdir(base):
        continue
    actual = set()
    for dirpath, _, names in os.walk(base):
        for name in names:
            if name.endswith((".cpp", ".hpp", ".in")):
                actual |= set(top_include.findall(open(os.path.join(dirpath, name), errors="replace").read()))
    actual = {d for d in actual if d in ours and d != folder}
    listed = set(re.findall(r"\b(" + "|".join(ours) + r")\b", rows.get(folder, ""))) - {folder}
    if folder in rows and listed != actual:
        problems.append(f"README.md, Layout: {folder}/ depends on {', '.join(sorted(actual)) or 'nothing of ours'}; "
                        f"the table says {rows[folder]}")

print(f"{checked} includes checked against the layers {' < '.join(layers)}")
if problems:
    print("\n".join(problems), file=sys.stderr)
    sys.exit(1)
