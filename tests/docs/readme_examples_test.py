#!/usr/bin/env python3
"""The README's examples, run: every complete scenario in a ```yaml block flies and passes
its own expectations, every vehicle file passes `quadsim check`, every file and link the
README names exists, and every `quadsim VERB` it shows is a verb that answers --help.

    readme_examples_test.py QUADSIM README

Standard library only; run by ctest as docs/readme_examples.
"""
import os
import re
import subprocess
import sys
import tempfile


def blocks(text, lang):
    """(line number, body) of each fenced block whose info string is `lang`."""
    out, current, start, body = [], None, 0, []
    for number, line in enumerate(text.split("\n"), 1):
        if not line.startswith("```"):
            body.append(line)
            continue
        if current is None:
            current, start, body = line[3:].strip(), number, []
        else:
            if current == lang:
                out.append((start, "\n".join(body) + "\n"))
            current = None
    return out


def kind(body):
    """'scenario', 'vehicle' or None (a fragment) for a YAML block."""
    keys = {m.group(1) for m in re.finditer(r"^([a-z_]+):", body, re.M)}
    if "rotors" in keys and "mass_kg" in keys:
        return "vehicle"
    if {"name", "vehicle", "duration_s"} <= keys:
        return "scenario"
    return None


def run(cmd):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    return p.returncode, p.stdout


def main():
    quadsim, readme = sys.argv[1], sys.argv[2]
    root = os.path.dirname(os.path.abspath(readme))
    text = open(readme, encoding="utf-8").read()
    problems = []
    flown = checked = 0
    with tempfile.TemporaryDirectory() as tmp:
        for line, body in blocks(text, "yaml"):
            k = kind(body)
            if k is None:
                continue
            name = re.search(r"^name:\s*(\S+)", body, re.M).group(1)
            path = os.path.join(tmp, f"{name}.{k}.yaml" if k == "vehicle" else f"{name}.yaml")
            with open(path, "w", encoding="utf-8") as f:
                f.write(body)
            rc, out = run([quadsim, "check", path])
            if rc != 0:
                problems.append(f"README.md:{line}: the {k} example is refused by quadsim check:\n{out}")
                continue
            checked += 1
            if k == "scenario":
                rc, out = run([quadsim, "run", path, "--quiet", "--out", os.path.join(tmp, "runs", name)])
                if rc != 0:
                    problems.append(f"README.md:{line}: the scenario example {name} exits {rc}:\n{out}")
                flown += 1
    # Files the README names in the tree, and its relative links.
    named = set(re.findall(r"(?<![\w/.-])((?:scenarios|examples|vehicles|docs|tools|tests)/[\w./-]+\.(?:yaml|md|py|cc|png|sh))", text))
    named |= {m for m in re.findall(r"\]\(([^)#:]+)\)", text)}
    for rel in sorted(named):
        if "my_case" in rel or "NAME" in rel or "/x." in rel:  # placeholders and what the recipes create
            continue
        if not os.path.exists(os.path.join(root, rel)):
            problems.append(f"README.md names {rel}, which does not exist")
    code = "".join(body for _, body in blocks(text, "sh") + blocks(text, ""))
    verbs = set(re.findall(r"^\s*quadsim ([a-z][a-z-]+)\b", code, re.M))
    for verb in sorted(verbs):
        rc, out = run([quadsim, verb, "--help"])
        if rc != 0:
            problems.append(f"README.md shows `quadsim {verb}`, but `quadsim {verb} --help` exits {rc}:\n{out}")
    for p in problems:
        print(p)
    print(f"readme_examples: {flown} scenarios flown, {checked} files checked, {len(named)} paths, "
          f"{len(verbs)} verbs; {len(problems)} problem(s)")
    return 1 if problems or flown == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
