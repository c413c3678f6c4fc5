#!/usr/bin/python3
"""Prints every XML file under a folder as JSON, for the FlightGear aircraft tests
(tests/realtime/fg_aircraft_check.cc).

usage: xml_to_json.py FOLDER
Parses with Python's xml.etree, which uses expat, the parser FlightGear's own XML reader
is built on: what fails here fails there. Prints one object keyed by the path of each
file relative to FOLDER: {"tree": ELEMENT} or, when it does not parse,
{"error": "PATH: line L, column C: message"}. An ELEMENT is
{"tag": ..., "attrib": {...}, "text": "...", "children": [ELEMENT...]} (text stripped,
comments dropped). One run for the whole folder: a Python start costs about a second on a
busy machine.
"""
import json
import os
import sys
import xml.etree.ElementTree as ET


def element(e):
    return {"tag": e.tag, "attrib": dict(e.attrib), "text": (e.text or "").strip(),
            "children": [element(c) for c in e]}


def main():
    root = sys.argv[1]
    if not os.path.isdir(root):
        print("%s: no such folder" % root, file=sys.stderr)
        return 1
    out = {}
    for folder, _, files in sorted(os.walk(root)):
        for f in sorted(files):
            if not f.endswith(".xml"):
                continue
            rel = os.path.relpath(os.path.join(folder, f), root)
            try:
                out[rel] = {"tree": element(ET.parse(os.path.join(folder, f)).getroot())}
            except ET.ParseError as err:
                line, column = err.position
                out[rel] = {"error": "%s: line %d, column %d: %s" % (rel, line, column, str(err).split(":")[0])}
    json.dump(out, sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main())
