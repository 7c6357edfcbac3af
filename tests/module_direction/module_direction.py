#!/usr/bin/python3
"""Fails when the module layering is broken (tests/module_direction/CMakeLists.txt).

- A header under include/fwslam/io includes a header of a module that io must
  not know (io holds file formats: it sits on core and geometry only).
- fw_synth's link closure (computed by CMake at configure time) holds Ceres or
  fwslam_slam: the renderer needs neither.
Prints every violation, one per line, and exits 1 if there is any.
"""
import argparse
import pathlib
import re
import sys

IO_ALLOWED = {"core", "geometry", "io"}
FW_SYNTH_FORBIDDEN = re.compile(r"(^|[/:])(Ceres::ceres|ceres|libceres[^/]*|fwslam_slam)$")
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]fwslam/([a-z_]+)/([^">]+)[">]')


def io_header_violations(include_dir):
    violations = []
    io_dir = include_dir / "fwslam" / "io"
    headers = sorted(io_dir.rglob("*.h"))
    if not headers:
        violations.append(f"{io_dir}: no headers found (wrong --include-dir?)")
    for header in headers:
        for number, line in enumerate(header.read_text().splitlines(), start=1):
            match = INCLUDE.match(line)
            if match and match.group(1) not in IO_ALLOWED:
                violations.append(f"{header}:{number}: io includes fwslam/{match.group(1)}/{match.group(2)}"
                                  f" (io may include only {', '.join(sorted(IO_ALLOWED))})")
    return violations


def fw_synth_link_violations(links_file):
    links = [line.strip() for line in links_file.read_text().splitlines() if line.strip()]
    if "fw_synth" not in links:
        return [f"{links_file}: not fw_synth's link closure"]
    return [f"fw_synth links {link} (the renderer must link neither Ceres nor fwslam_slam)"
            for link in links if FW_SYNTH_FORBIDDEN.search(link)]


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--include-dir", type=pathlib.Path, required=True)
    parser.add_argument("--fw-synth-links", type=pathlib.Path, required=True)
    args = parser.parse_args()
    violations = io_header_violations(args.include_dir) + fw_synth_link_violations(args.fw_synth_links)
    for violation in violations:
        print(violation)
    if violations:
        return 1
    print("module direction: io headers and fw_synth's links are clean")
    return 0


if __name__ == "__main__":
    sys.exit(main())
