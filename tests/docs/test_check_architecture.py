"""check_architecture.py on a small made-up repository: every kind of name it
checks passes when it exists and is reported, by name, when it does not."""

import contextlib
import io
import os
import tempfile
import textwrap
import unittest

import check_architecture

FILES = {
    'CMakeLists.txt': 'add_library(fwslam INTERFACE)\nadd_subdirectory(src/core)\n',
    'cmake/helpers.cmake': 'function(fwslam_add_module name)\nendfunction()\n',
    'src/core/CMakeLists.txt': 'fwslam_add_module(core SOURCES queue.cc)\nfwslam_add_tool(mono_fw SOURCES m.cc)\n',
    'src/core/queue.cc': 'void StartWorker() { NameCurrentThread("fw_worker"); }\n',
    'include/fwslam/core/queue.h': textwrap.dedent('''\
        template <typename T>
        class BlockingQueue {
         public:
          bool Push(T item);
        };
        struct Item final : public Base {
        };
        class Forward;
        using Callback = int;
        void StartWorker();
        '''),
    'config/reference.yaml': 'System.deterministic: 0\n',
}


def readme(architecture):
    return '# Project\n\n## Architecture\n\n' + architecture + '\n\n## Layout\n\n`NotChecked`\n'


class CheckArchitectureTest(unittest.TestCase):

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = self.tmp.name
        for path, text in FILES.items():
            full = os.path.join(self.root, path)
            os.makedirs(os.path.dirname(full), exist_ok=True)
            with open(full, 'w') as f:
                f.write(text)

    def tearDown(self):
        self.tmp.cleanup()

    def run_check(self, architecture):
        path = os.path.join(self.root, 'README.md')
        with open(path, 'w') as f:
            f.write(readme(architecture))
        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            status = check_architecture.main(['--root', self.root])
        return status, err.getvalue()

    def test_existing_names_pass(self):
        status, err = self.run_check(
            '`BlockingQueue<Item>` and `BlockingQueue::Push` in `include/fwslam/core/queue.h`, '
            '`include/fwslam/<module>/`, `src/*/CMakeLists.txt`, `fwslam_core`, `fwslam`, `mono_fw`, '
            '`fwslam_add_module`, '
            'thread `fw_worker`, `StartWorker()`, `System.deterministic`, `Callback`, '
            'plain words `--realtime`, `T_c_w`, `NOT_INITIALIZED` and `42`.')
        self.assertEqual(status, 0, err)
        self.assertEqual(err, '')

    def test_each_kind_of_made_up_name_is_reported(self):
        cases = {
            '`MadeUpTracker`': 'class MadeUpTracker',
            '`Forward`': 'class Forward',  # Only forward-declared.
            '`BlockingQueue::Pop`': 'member Pop',
            '`include/fwslam/core/missing.h`': 'path include/fwslam/core/missing.h',
            '`src/nowhere/`': 'path src/nowhere/',
            '`fwslam_nowhere`': 'target fwslam_nowhere',
            '`fw_ghost`': 'fw_ghost is neither',
            '`StopWorker()`': 'function StopWorker',
            '`System.madeUpKey`': 'settings key System.madeUpKey',
        }
        for span, expected in cases.items():
            with self.subTest(span=span):
                status, err = self.run_check('See ' + span + ' and `BlockingQueue`.')
                self.assertEqual(status, 1)
                self.assertIn(expected, err)
                self.assertEqual(len(err.strip().splitlines()), 1, err)

    def test_every_missing_name_is_listed(self):
        status, err = self.run_check('`GhostA`, `GhostB` and `src/ghost.cc`.')
        self.assertEqual(status, 1)
        for name in ('GhostA', 'GhostB', 'src/ghost.cc'):
            self.assertIn(name, err)

    def test_only_the_architecture_section_is_read(self):
        # `NotChecked` sits under the next heading (see readme()).
        status, err = self.run_check('`BlockingQueue`')
        self.assertEqual(status, 0, err)

    def test_missing_section_is_an_input_error(self):
        path = os.path.join(self.root, 'README.md')
        with open(path, 'w') as f:
            f.write('# Project\n\nNo architecture here.\n')
        err = io.StringIO()
        with contextlib.redirect_stderr(err):
            status = check_architecture.main(['--root', self.root])
        self.assertEqual(status, 2)
        self.assertIn('README.md: has no "## Architecture" section', err.getvalue())


if __name__ == '__main__':
    unittest.main()
