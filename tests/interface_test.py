#!/usr/bin/env python3
"""The public interface's version is held to its headers' text.

Usage: interface_test.py SOURCE_DIR [--update | --self-test]

The public headers (wmsim/*.hpp) are what a plugin is built against. Their code, with comments
and the layout of white space taken out, is hashed (SHA-256, the headers in name order) and the
hash is checked in beside the version it belongs to (wmsim/interface.sha256: "VERSION HASH").
The test fails when the code changed while kWorldModelInterfaceVersion stayed the same, when the
version changed but the file was not updated, and when docs/plugins.md has no changelog entry for
the version. --update rewrites the file once the version is raised; --self-test checks the check
on a copy: a changed comment passes, a changed declaration fails.
"""
import hashlib
import os
import re
import shutil
import subprocess
import sys
import tempfile


def code_of(text):
    """The text without comments, every run of white space one space (string literals kept)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            i = n if j < 0 else j + 2
            out.append(" ")
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(text[i : j + 1])
            i = j + 1
        else:
            out.append(c)
            i += 1
    return re.sub(r"\s+", " ", "".join(out)).strip()


source = sys.argv[1]
if "--self-test" in sys.argv[2:]:
    with tempfile.TemporaryDirectory() as copy:
        shutil.copytree(os.path.join(source, "wmsim"), os.path.join(copy, "wmsim"))
        os.mkdir(os.path.join(copy, "docs"))
        shutil.copy(os.path.join(source, "docs", "plugins.md"), os.path.join(copy, "docs"))
        types = os.path.join(copy, "wmsim", "types.hpp")
        original = open(types, encoding="utf-8").read()

        def check(text):
            open(types, "w", encoding="utf-8").write(text)
            return subprocess.run([sys.executable, __file__, copy], capture_output=True, text=True)

        comment = check(original.replace("namespace wmsim {", "namespace wmsim {\n// a new remark\n", 1))
        code = check(original.replace("double x = 0.0;", "double x = 1.0;", 1))
        if comment.returncode != 0:
            sys.exit("a changed comment failed the check: " + comment.stdout)
        if code.returncode == 0 or "changed but kWorldModelInterfaceVersion is still" not in code.stdout:
            sys.exit("a changed declaration passed the check: " + code.stdout)
    print("a changed comment passes, a changed declaration fails")
    sys.exit(0)
folder = os.path.join(source, "wmsim")
headers = sorted(f for f in os.listdir(folder) if f.endswith(".hpp"))
h = hashlib.sha256()
for name in headers:
    h.update(name.encode() + b"\0")
    h.update(code_of(open(os.path.join(folder, name), encoding="utf-8").read()).encode() + b"\0")
digest = h.hexdigest()
world_model = open(os.path.join(folder, "world_model.hpp"), encoding="utf-8").read()
m = re.search(r"kWorldModelInterfaceVersion = (\d+);", world_model)
if not m:
    sys.exit("wmsim/world_model.hpp: no kWorldModelInterfaceVersion")
version = int(m.group(1))
record = os.path.join(folder, "interface.sha256")
if "--update" in sys.argv[2:]:
    open(record, "w", encoding="utf-8").write(f"{version} {digest}\n")
    print(f"wmsim/interface.sha256: version {version}, {digest}")
    sys.exit(0)
recorded_version, recorded_digest = open(record, encoding="utf-8").read().split()
problems = []
if int(recorded_version) == version and recorded_digest != digest:
    problems.append(
        f"the public headers (wmsim/) changed but kWorldModelInterfaceVersion is still {version}: raise it, "
        "say what changed in docs/plugins.md (Interface versions), then run tests/interface_test.py . --update"
    )
elif int(recorded_version) != version:
    problems.append(
        f"kWorldModelInterfaceVersion is {version} but wmsim/interface.sha256 records {recorded_version}: "
        "run tests/interface_test.py . --update"
    )
plugins = open(os.path.join(source, "docs", "plugins.md"), encoding="utf-8").read()
if not re.search(rf"^\| {version} \|", plugins, re.M):
    problems.append(f"docs/plugins.md: the table of interface versions has no row for version {version}")
for p in problems:
    print(p)
if problems:
    sys.exit(1)
print(f"{len(headers)} public headers, interface version {version}, {digest[:16]}")
