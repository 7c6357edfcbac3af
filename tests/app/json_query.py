#!/usr/bin/python3
"""Prints values of a JSON file for the C++ tests, one line per path.

    json_query.py FILE PATH...

A PATH is dotted keys and list indices (summary.tracked_fraction,
frames.0.state); a trailing '#' gives a list's length (frames.#). Each value is
printed as compact JSON. The file is parsed by Python's json module with NaN
and Infinity refused, so a malformed file fails here. Exit status 2 with one line on stderr on an
invalid file or a path that does not exist.
"""
import json
import sys


def reject_constant(name: str):
    """NaN and Infinity are not JSON, although Python's json accepts them."""
    raise ValueError(f"{name} is not valid JSON")


def lookup(document, path: str):
    value = document
    for part in path.split("."):
        if part == "#":
            return len(value)
        if isinstance(value, list):
            value = value[int(part)]
        else:
            value = value[part]
    return value


def main() -> int:
    if len(sys.argv) < 2:
        print("usage: json_query.py FILE PATH...", file=sys.stderr)
        return 2
    try:
        with open(sys.argv[1], encoding="utf-8") as f:
            document = json.load(f, parse_constant=reject_constant)
    except (OSError, ValueError) as e:
        print(f"json_query.py: {sys.argv[1]}: {e}", file=sys.stderr)
        return 2
    for path in sys.argv[2:]:
        try:
            value = lookup(document, path)
        except (KeyError, IndexError, ValueError, TypeError):
            print(f"json_query.py: {sys.argv[1]}: no {path}", file=sys.stderr)
            return 2
        print(json.dumps(value, separators=(",", ":")))
    return 0


if __name__ == "__main__":
    sys.exit(main())
