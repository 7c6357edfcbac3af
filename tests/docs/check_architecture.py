#!/usr/bin/env python3
"""Checks that the README's Architecture section names only things that exist.

The section is the text from the heading "## Architecture" to the next "## "
heading. Every `backticked` span in it is read as one of:

  - a path (it holds a '/' or ends in a source-file extension): it must exist,
    relative to the repository root; a placeholder part such as <module> or *
    ends the checked prefix (`include/fwslam/<module>/` checks include/fwslam/);
  - a CMake function (`fwslam_add_module`): it must be declared by function(...);
  - a CMake target (`fwslam`, `fwslam_<name>`, `bow`): it must be declared by an
    add_library(...) or fwslam_add_module(...) call in a CMakeLists.txt;
  - an executable or a thread name (`mono_fw`, `fw_<name>`): an
    add_executable / fwslam_add_tool target, or a thread name given as the
    string literal "fw_<name>" in the sources;
  - a settings key (`Section.key`): it must appear in config/reference.yaml;
  - a function call (`Name()`, `Class::Method()`): `Name` must be declared as
    `Name(` in the sources;
  - otherwise every CamelCase identifier in it is a type: `X` must be defined as
    class/struct/enum class X {...} or `using X =` in include/, src/, Examples/
    or Thirdparty/; in `X::Y` the member `Y` must also appear in a file that
    defines X.

Anything else (numbers, lower-case words, options like --realtime) is not
checked. Prints one line per name it cannot find and exits 1 if there is one;
exits 2 when the README or its section cannot be read.

Usage: check_architecture.py [--root REPO] [--readme FILE]
"""

import argparse
import os
import re
import sys

SOURCE_EXTENSIONS = ('.h', '.hpp', '.cc', '.cpp')
PATH_EXTENSIONS = SOURCE_EXTENSIONS + ('.txt', '.py', '.sh', '.md', '.yaml', '.cmake', '.bin', '.json')
CODE_FOLDERS = ('include', 'src', 'Examples', 'Thirdparty')
SKIPPED_FOLDERS = {'.git', 'build'}

CAMEL_CASE = re.compile(r'^[A-Z][A-Za-z0-9]*[a-z][A-Za-z0-9]*$')
IDENTIFIER_CHAIN = re.compile(r'[A-Za-z_][A-Za-z0-9_]*(?:::[A-Za-z_][A-Za-z0-9_]*)*')
TARGET = re.compile(r'^(fwslam(_[a-z_]+)?|bow)$')
EXECUTABLE_OR_THREAD = re.compile(r'^(mono_fw|fw_[a-z0-9_]+)$')
SETTINGS_KEY = re.compile(r'^[A-Z][A-Za-z0-9]*\.[a-z][A-Za-z0-9]*$')
FUNCTION_CALL = re.compile(r'^((?:[A-Za-z_][A-Za-z0-9_]*::)*)([A-Za-z_][A-Za-z0-9_]*)\(\)$')


def architecture_section(readme_text):
    """The lines after '## Architecture' up to the next level-2 heading, or None."""
    lines = readme_text.splitlines()
    start = None
    for i, line in enumerate(lines):
        if start is None:
            if re.match(r'^## Architecture\s*$', line):
                start = i + 1
        elif line.startswith('## '):
            return '\n'.join(lines[start:i])
    return None if start is None else '\n'.join(lines[start:])


def backticked_spans(text):
    return re.findall(r'`([^`\n]+)`', text)


class Repository:
    """What the repository declares, read once."""

    def __init__(self, root):
        self.root = root
        self.code_files = []  # (path, text) of every C++ file under CODE_FOLDERS.
        self.cmake_texts = []
        for top, dirs, files in os.walk(root):
            dirs[:] = [d for d in dirs if d not in SKIPPED_FOLDERS and not d.startswith('build')]
            relative_top = os.path.relpath(top, root)
            in_code = relative_top.split(os.sep)[0] in CODE_FOLDERS
            for name in files:
                path = os.path.join(top, name)
                if name == 'CMakeLists.txt' or name.endswith('.cmake'):
                    self.cmake_texts.append(read_text(path))
                elif in_code and name.endswith(SOURCE_EXTENSIONS):
                    self.code_files.append((path, read_text(path)))
        cmake = '\n'.join(self.cmake_texts)
        self.libraries = set(re.findall(r'add_library\(\s*([A-Za-z0-9_]+)', cmake))
        self.libraries |= {'fwslam_' + m for m in re.findall(r'fwslam_add_module\(\s*([A-Za-z0-9_]+)', cmake)}
        self.cmake_functions = set(re.findall(r'(?<![A-Za-z_])function\(\s*([A-Za-z0-9_]+)', cmake))
        self.executables = set(re.findall(r'(?:add_executable|fwslam_add_tool)\(\s*([A-Za-z0-9_]+)', cmake))
        reference = os.path.join(root, 'config', 'reference.yaml')
        self.reference_yaml = read_text(reference) if os.path.exists(reference) else ''
        self._type_files = {}

    def files_defining_type(self, name):
        if name not in self._type_files:
            definition = re.compile(
                r'\b(?:class|struct)\s+' + name + r'\b(?:\s+final)?\s*(?::[^;{]*)?\{'
                r'|\busing\s+' + name + r'\s*=')
            self._type_files[name] = [text for _, text in self.code_files if definition.search(text)]
        return self._type_files[name]

    def declares_function(self, name):
        call = re.compile(r'\b' + name + r'\s*\(')
        return any(call.search(text) for _, text in self.code_files)

    def names_thread(self, name):
        literal = '"' + name + '"'
        return any(literal in text for _, text in self.code_files)


def read_text(path):
    with open(path, encoding='utf-8', errors='replace') as f:
        return f.read()


def looks_like_path(span):
    return '/' in span or span.endswith(PATH_EXTENSIONS)


def check_path(repo, span):
    prefix = re.split(r'[<*{]', span, maxsplit=1)[0]
    if not prefix:
        return None
    if os.path.exists(os.path.join(repo.root, prefix)):
        return None
    return 'path %s does not exist' % prefix


def check_type_chain(repo, chain):
    """Problems with one identifier chain such as fwslam::System::TrackMonocular."""
    parts = chain.split('::')
    problems = []
    owner_files = None
    for part in parts:
        if owner_files is not None:
            if not any(re.search(r'\b' + part + r'\b', text) for text in owner_files):
                problems.append('member %s is not in the files that define %s' % (part, owner))
            owner_files = None
            continue
        if CAMEL_CASE.match(part):
            owner = part
            owner_files = repo.files_defining_type(part)
            if not owner_files:
                problems.append('class %s is not defined (class/struct/using) in %s'
                                % (part, ', '.join(CODE_FOLDERS)))
                owner_files = None
    return problems


def check_span(repo, span):
    """The problems found with one backticked span (empty when it is fine)."""
    span = span.strip()
    if looks_like_path(span):
        problem = check_path(repo, span)
        return [problem] if problem else []
    if span in repo.cmake_functions:
        return []
    if TARGET.match(span):
        return [] if span in repo.libraries else ['target %s is not declared by add_library or '
                                                  'fwslam_add_module' % span]
    if EXECUTABLE_OR_THREAD.match(span):
        if span in repo.executables or repo.names_thread(span):
            return []
        return ['%s is neither an executable target nor a thread name' % span]
    if SETTINGS_KEY.match(span):
        if re.search(r'^' + re.escape(span) + r'\s*:', repo.reference_yaml, re.MULTILINE):
            return []
        return ['settings key %s is not in config/reference.yaml' % span]
    call = FUNCTION_CALL.match(span)
    if call:
        problems = check_type_chain(repo, call.group(1)[:-2]) if call.group(1) else []
        if not repo.declares_function(call.group(2)):
            problems.append('function %s is not declared in %s' % (call.group(2), ', '.join(CODE_FOLDERS)))
        return problems
    problems = []
    for chain in IDENTIFIER_CHAIN.findall(span):
        problems += check_type_chain(repo, chain)
    return problems


def main(argv):
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--root', default=os.path.normpath(os.path.join(here, '..', '..')))
    parser.add_argument('--readme', help='default: ROOT/README.md')
    args = parser.parse_args(argv)
    readme = args.readme or os.path.join(args.root, 'README.md')
    try:
        section = architecture_section(read_text(readme))
    except OSError as e:
        print('%s: cannot be read: %s' % (readme, e.strerror), file=sys.stderr)
        return 2
    if section is None:
        print('%s: has no "## Architecture" section' % readme, file=sys.stderr)
        return 2
    repo = Repository(args.root)
    spans = backticked_spans(section)
    problems = []
    for span in spans:
        for problem in check_span(repo, span):
            if problem not in problems:
                problems.append(problem)
    for problem in problems:
        print('%s: Architecture: %s' % (readme, problem), file=sys.stderr)
    if problems:
        return 1
    print('%s: Architecture: %d names checked, all exist' % (readme, len(spans)))
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
