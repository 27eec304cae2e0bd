#!/usr/bin/env python3
"""Every wmsim command the README (and docs/cli.md, its command reference) shows, run as a reader
would run it.

Usage: readme_test.py SOURCE_DIR BUILD_DIR WORK_DIR PYTHON3

PYTHON3 is the interpreter the module was built for; the README's `python3` stands for it.

Commands are taken from the README's code blocks (lines starting with `wmsim ` or
`build/sim/wmsim `, `\\` continuations joined) and from its inline code spans that start with
`wmsim `. Each runs from a scratch folder that sees the repository's `scenarios/` and `build/`,
made cheap (`--duration 2`, `--seeds 1` unless the command gives them), in the order the README
gives them, so a report reads the sweep before it. Placeholders (DIR, RUN_DIR) stand for a sweep
and a run this test makes first. A span that is a synopsis (brackets, `|`, `...`) or a fragment of
a sentence is listed below with the reason it is not run: a new command in the README must be
either runnable or listed, or this test fails. The README's example error lines are checked
against what wmsim prints for the inputs they describe.
"""
import os
import re
import shlex
import subprocess
import sys

source, build, work, python3 = sys.argv[1:5]
wmsim = os.path.join(build, "sim", "wmsim")
# The README and the command reference it points to.
readme = "\n".join(open(os.path.join(source, name), encoding="utf-8").read() for name in ("README.md", "docs/cli.md"))

# Spans that are parts of sentences, not commands, with what stands in for them.
FRAGMENTS = {
    "wmsim help": "run below as `wmsim help`",
    "wmsim validate": "a verb in a sentence; validate runs below",
    "wmsim export": "a verb in a sentence; export runs below",
    "wmsim run": "a verb in a sentence; run runs below",
    "wmsim variants": "a verb in a sentence; variants runs below",
    "wmsim report DIR": "runs below",
    "wmsim run --out DIR": "runs below with DIR a scratch folder",
    "wmsim sweep DIR --status": "runs below",
    "wmsim plot RUN_DIR --over-time": "runs below",
    # The C++ example plugin's sweep is built and run by sim/ExamplePlugin (example_plugin_test.sh).
    "wmsim sweep --plugin build/libball_ekf.so --variants T,EKF --out DIR": "sim/ExamplePlugin runs it",
    "wmsim benchmark": "a verb in a sentence; benchmark --list runs below",
    # A plugin's entry is run by sim/Benchmark (the test plugins); this one's library is built by
    # sim/ExamplePlugin.
    "wmsim benchmark --plugin build/libball_ekf.so --variants EKF --out DIR": "sim/Benchmark runs a plugin entry",
    "wmsim network fit": "a verb in a sentence; network fit runs below on venue.csv",
    "wmsim run DIR/network.yaml": "runs below as out/fit-venue/network.yaml",
}

failures = []


def run(cmd, cwd, expect_rc=0):
    p = subprocess.run(cmd, cwd=cwd, shell=True, capture_output=True, text=True, timeout=900)
    if p.returncode != expect_rc:
        failures.append(f"{cmd}\n  exit {p.returncode} (expected {expect_rc})\n  {p.stderr.strip()[-800:]}")
    return p


def cheap(cmd):
    """The command with a short duration and one seed, unless it sets them."""
    words = shlex.split(cmd)
    if len(words) < 2 or words[1] not in ("run", "sweep", "validate"):
        return cmd
    if words[1] == "sweep" and "--status" in words:
        return cmd
    extra = []
    if "--duration" not in words:
        extra += ["--duration", "2"]
    if words[1] == "sweep" and "--seeds" not in words:
        extra += ["--seeds", "1"]
    return cmd + " " + " ".join(extra)


# ---- the commands ---------------------------------------------------------------------------
commands = []  # (command, where in the README)
in_block = False
lang = ""
pending = ""
for number, line in enumerate(readme.split("\n"), 1):
    if line.startswith("```"):
        in_block = not in_block
        lang = line[3:].strip()
        continue
    if in_block and lang in ("", "sh"):
        text = pending + line.split("  #")[0].rstrip() if pending else line.split("  #")[0].rstrip()
        if text.endswith("\\"):
            pending = text[:-1]
            continue
        pending = ""
        if text.startswith("build/sim/wmsim ") or text.startswith("wmsim "):
            commands.append((text.strip(), number))
        continue
    if not in_block:
        for span in re.findall(r"`([^`]+)`", line):
            if span.startswith("wmsim "):
                commands.append((span.strip(), number))

# A synopsis (docs/cli.md checks them against `wmsim help`): brackets, alternatives, "..." or a
# placeholder other than DIR and RUN_DIR.
synopsis = re.compile(r"key\.path|[\[|{]|\.\.\.|\b(FILE|KEY|SCENARIO|NET|ARG|ROBOT|LEVEL|SIZE)\b")
runnable = [(cmd, number) for cmd, number in commands if cmd not in FRAGMENTS and not synopsis.search(cmd)]
os.makedirs(work, exist_ok=True)
subprocess.run(f"rm -rf {shlex.quote(work)}/*", shell=True, check=True)
for name in ("scenarios", "examples"):
    os.symlink(os.path.join(source, name), os.path.join(work, name))
os.makedirs(os.path.join(work, "build", "sim"))
os.symlink(wmsim, os.path.join(work, "build", "sim", "wmsim"))
os.symlink(os.path.join(build, "python"), os.path.join(work, "build", "python"))
env_path = os.path.join(work, "build", "sim")
os.environ["PATH"] = env_path + os.pathsep + os.environ["PATH"]

# The venue's measured trace the README replays and fits: milliseconds, one per line, as
# ping-like tools write them, slow and lossy stretches among fast ones.
with open(os.path.join(work, "venue.csv"), "w", encoding="utf-8") as f:
    for i in range(1200):
        slow = (i // 150) % 3 == 2
        if (i * 7919) % 100 < (40 if slow else 3):
            f.write("lost\n")
        else:
            f.write(f"{(120 if slow else 15) + (i * 104729) % 37 * (4 if slow else 0.5):.1f}\n")

# What the placeholders stand for.
run(f"wmsim sweep --variants P,T --networks good --seeds 2 --duration 2 --record errors --out placeholder-dir", work)
run(f"wmsim run --duration 2 --record errors --out placeholder-run", work)
run("wmsim run --duration 2", work)  # runs/T-good-1, which the README reruns from its scenario.yaml
subst = {"RUN_DIR": "placeholder-run", "DIR": "placeholder-dir"}

ran = 0
for cmd, number in runnable:
    c = cmd
    for k, v in subst.items():
        c = re.sub(rf"\b{k}\b", v, c)
    run(cheap(c), work)
    ran += 1

# The placeholder forms named in FRAGMENTS, and the bare verbs.
for c in ("wmsim help", "wmsim --version", "wmsim variants", "wmsim validate --duration 2",
          "wmsim report placeholder-dir", "wmsim sweep placeholder-dir --status",
          "wmsim plot placeholder-run --over-time", "wmsim export placeholder-run --mcap placeholder.mcap",
          "wmsim run --duration 2 --out scratch-run", "wmsim benchmark --list"):
    run(c, work)

# The Python one-liner.
for span in re.findall(r"`(PYTHONPATH=[^`]+)`", readme):
    command = re.sub(r"\bpython3\b", python3, span)
    # In the sanitizer build the interpreter needs the sanitizers' runtimes first.
    preload = os.environ.get("README_TEST_PRELOAD", "")
    if preload:
        command = f"LD_PRELOAD={shlex.quote(preload)} ASAN_OPTIONS=detect_leaks=0 " + command
    run(command, work)
    ran += 1

# ---- the example options: each --set a scenario takes, each --grid a sweep plans -------------
for span in re.findall(r"`(--(?:set|grid|vary) [^`]+)`", readme):
    option, value = span.split(" ", 1)
    if re.search(r"\.\.\.|\bKEY\b|\bV1\b|key\.path", value) or value.startswith("plugins."):
        continue  # a synopsis, or a plugin's key (docs/plugins.md's examples, sim/ExamplePlugin)
    if option == "--set":
        run(f"wmsim validate --set {shlex.quote(value)} --duration 2", work)
    else:
        run(f"wmsim sweep {option} {shlex.quote(value)} --variants T --networks good --seeds 1 --duration 1 "
            f"--out {shlex.quote('grid-' + str(ran))}", work)
    ran += 1

# ---- the example errors -------------------------------------------------------------------
errors = [l for l in readme.split("\n") if l.startswith("wmsim: ")]
if not errors:
    failures.append("README: no example error lines found")
for line in errors:
    m = re.match(r"wmsim: bad\.yaml:(\d+):(\d+): ([\w.]+): (\S+) ", line)
    if m:
        row, col, key, value = int(m[1]), int(m[2]), m[3], m[4]
        parts = key.split(".")
        # A file that holds the key's value at that line and column.
        lines = ["seed: 1"] * (row - len(parts))
        for depth, part in enumerate(parts[:-1]):
            lines.append("  " * depth + part + ":")
        head = "  " * (len(parts) - 1) + parts[-1] + ":"
        lines.append(head + " " * max(1, col - 1 - len(head)) + value)
        open(os.path.join(work, "bad.yaml"), "w").write("\n".join(lines) + "\n")
        p = run("wmsim validate bad.yaml", work, expect_rc=2)
    else:
        m = re.match(r"wmsim: (--network) (\S+):", line)
        if not m:
            failures.append(f"README: example error line not understood: {line}")
            continue
        p = run(f"wmsim validate --network {m[2]}", work, expect_rc=2)
    if p.stderr.strip() != line:
        failures.append(f"README shows\n  {line}\nwmsim prints\n  {p.stderr.strip()}")

print(f"{ran} README commands and options run, {len(errors)} example errors checked")
if failures:
    print("\n\n".join(failures), file=sys.stderr)
    sys.exit(1)
