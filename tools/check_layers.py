#!/usr/bin/env python3
"""Checks the one-way dependency rule of DESIGN.md section 1 on a source tree.

Every `#include "..."` in a C or C++ file, and every project library named in a
CMakeLists.txt's target_link_libraries (or quadsim_engine_library) call, must point to
the file's own layer or to one the RULES table below lets it see. A violation is printed
as `file:line: rule: ...` and makes the exit code 1.

    tools/check_layers.py [ROOT]        ROOT defaults to the tree this script is in
    tools/check_layers.py --rules       prints the table

Standard library only (Debian's python3); run by ctest as architecture/layers.
"""

import os
import re
import sys

# Engine layers, lowest first. config (YAML reading) sits beside core: only the parsers
# above engine/ use it, so no other engine layer may include it.
ENGINE_ORDER = ["engine/core", "engine/physics", "engine/sensors", "engine/estimation",
                "engine/control", "engine/sim"]
# The folder engine/ itself: its CMakeLists defines quadsim_engine, the whole engine.
ENGINE_ALL = set(ENGINE_ORDER) | {"engine/config", "engine"}

RULES = {
    "engine/core": set(),
    "engine/config": {"engine/core"},
    **{layer: set(ENGINE_ORDER[:i]) for i, layer in enumerate(ENGINE_ORDER) if i > 0},
    "engine": ENGINE_ALL - {"engine"},
    # Above the engine: each depends on engine types, and on its neighbours only as
    # today's code does.
    "vehicles": ENGINE_ALL,
    "faults": ENGINE_ALL,
    "hil": ENGINE_ALL | {"faults"},
    "autopilot": ENGINE_ALL | {"hil", "faults"},
    "realtime": ENGINE_ALL,
    "render": ENGINE_ALL,
    "monitor": ENGINE_ALL,
    # The scenario reader builds every component's config; the runner and CLI see all.
    "app/scenario": ENGINE_ALL | {"vehicles", "faults", "hil", "autopilot", "realtime", "render"},
    "app": ENGINE_ALL | {"vehicles", "faults", "hil", "autopilot", "realtime", "render", "monitor",
                         "app/scenario"},
    # The reference firmware reads scenario files but never links the runner.
    "fc": ENGINE_ALL | {"hil", "app/scenario"},
    "bench": ENGINE_ALL | {"vehicles", "faults", "hil", "realtime", "render", "monitor",
                           "app/scenario", "app", "autopilot"},
    # In-process controller examples build a Simulation as the runner does.
    "examples": ENGINE_ALL | {"vehicles", "app/scenario"},
    # The fuzz targets (fuzz/) call the parsers of outside input, wherever they live.
    "fuzz": ENGINE_ALL | {"vehicles", "faults", "hil", "autopilot", "realtime", "render",
                          "app/scenario", "app"},
    "tests": None,  # may include anything
}

SOURCE_ENDINGS = (".h", ".hh", ".hpp", ".c", ".cc", ".cpp", ".cxx", ".inl")
INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"')


def layer_of(rel):
    """The layer of a path relative to the root ('' for files at the root)."""
    parts = rel.replace(os.sep, "/").split("/")
    if len(parts) == 1:
        return ""
    if parts[0] == "engine":
        return "engine/" + parts[1] if len(parts) > 2 else "engine"
    if parts[0] == "app" and len(parts) > 2 and parts[1] == "scenario":
        return "app/scenario"
    return parts[0]


def allowed(src, dst):
    """Whether layer src may include or link layer dst."""
    if src == dst or dst == "":
        return True
    rule = RULES.get(src)
    return rule is None or dst in rule


def names(rule):
    """A rule's layers, with 'engine/*' standing for all of the engine."""
    if ENGINE_ALL <= rule:
        return ["engine/*"] + sorted(rule - ENGINE_ALL)
    return sorted(rule)


def describe(src):
    rule = RULES[src]
    if not rule:
        return f"{src} may include nothing outside itself"
    return f"{src} may include only " + ", ".join(names(rule))


def is_build_dir(path, name):
    return (name.startswith(".") or name.startswith("build")
            or os.path.exists(os.path.join(path, "CMakeCache.txt")))


def walk(root, want):
    """Paths relative to root of the files for which want(name) holds, build folders left out."""
    out = []
    for here, dirs, files in os.walk(root):
        dirs[:] = sorted(d for d in dirs if not is_build_dir(os.path.join(here, d), d))
        for f in sorted(files):
            if want(f):
                out.append(os.path.relpath(os.path.join(here, f), root))
    return out


def resolve(root, rel, target):
    """The root-relative path an include names: beside the file first, then from the root."""
    beside = os.path.normpath(os.path.join(os.path.dirname(rel), target))
    if os.path.exists(os.path.join(root, beside)):
        return beside
    from_root = os.path.normpath(target)
    if os.path.exists(os.path.join(root, from_root)) or layer_of(from_root) in RULES:
        return from_root
    return None  # a header from outside the tree (a quoted system or library header)


def check_includes(root, problems):
    for rel in walk(root, lambda f: f.endswith(SOURCE_ENDINGS)):
        src = layer_of(rel)
        if src not in RULES:
            problems.append(f"{rel}:1: rule: no layer rule for folder '{src}' "
                            "(add it to tools/check_layers.py RULES)")
            continue
        with open(os.path.join(root, rel), encoding="utf-8", errors="replace") as f:
            for number, line in enumerate(f, 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                target = resolve(root, rel, m.group(1))
                if target is None:
                    continue
                dst = layer_of(target)
                if not allowed(src, dst):
                    problems.append(f'{rel}:{number}: rule: {src} includes {dst} '
                                    f'("{m.group(1)}"); {describe(src)}')


def cmake_commands(text):
    """(name, args, line) of each command call in CMake text, comments removed."""
    text = re.sub(r'#[^\n]*', "", text)  # no '#' inside this project's CMake strings
    for m in re.finditer(r'\b([A-Za-z_][A-Za-z0-9_]*)\s*\(', text):
        depth, i = 1, m.end()
        while i < len(text) and depth:
            depth += {"(": 1, ")": -1}.get(text[i], 0)
            i += 1
        args = text[m.end():i - 1].split()
        yield m.group(1).lower(), args, text.count("\n", 0, m.start()) + 1


DEFINES = {"add_library", "add_executable", "quadsim_engine_library"}
LINKS = {"target_link_libraries", "quadsim_engine_library"}
KEYWORDS = {"PUBLIC", "PRIVATE", "INTERFACE", "SOURCES", "STATIC", "SHARED", "MODULE"}


def check_links(root, problems):
    files = walk(root, lambda f: f == "CMakeLists.txt")
    texts = {}
    for rel in files:
        with open(os.path.join(root, rel), encoding="utf-8", errors="replace") as f:
            texts[rel] = f.read()
    # Which layer defines each project target (the layer of its CMakeLists' folder).
    target_layer = {}
    for rel, text in texts.items():
        for name, args, _ in cmake_commands(text):
            if name in DEFINES and args and not args[0].startswith("$"):
                target_layer[args[0]] = layer_of(rel)
    for rel, text in texts.items():
        src = layer_of(rel)
        if src not in RULES:
            continue
        for name, args, line in cmake_commands(text):
            if name not in LINKS:
                continue
            linked = args[1:]
            if name == "quadsim_engine_library":  # only its PUBLIC and PRIVATE lists link
                keep, linked = False, []
                for a in args[1:]:
                    if a in KEYWORDS:
                        keep = a in ("PUBLIC", "PRIVATE")
                    elif keep:
                        linked.append(a)
            for lib in linked:
                dst = target_layer.get(lib)
                if dst is not None and not allowed(src, dst):
                    problems.append(f"{rel}:{line}: rule: {src} links {lib} of {dst}; "
                                    f"{describe(src)}")


def main(argv):
    if "--rules" in argv:
        for layer, rule in RULES.items():
            print(f"{layer:17} -> " + ("anything" if rule is None else
                                       ", ".join(names(rule)) or "(itself only)"))
        return 0
    args = [a for a in argv if not a.startswith("--")]
    root = os.path.abspath(args[0] if args else os.path.join(os.path.dirname(__file__), ".."))
    problems = []
    check_includes(root, problems)
    check_links(root, problems)
    for p in problems:
        print(p)
    if problems:
        print(f"check_layers: {len(problems)} violation(s) of the layer rule (DESIGN.md section 1)")
        return 1
    print(f"check_layers: {root}: every include and link points down")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
