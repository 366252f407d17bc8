#!/usr/bin/env python3
"""Tests of .ci/docs on small planted trees: it passes a clean tree and fails, naming the page,
the line and the link, on a dead link, a dead anchor, a key table that is out of date and a
command without its page.

    python3 tests/ci/docs_test.py [path/to/.ci/docs]
"""
import os
import subprocess
import sys
import tempfile
import textwrap
import unittest

CHECK = os.path.abspath(sys.argv.pop(1) if len(sys.argv) > 1 else
                        os.path.join(os.path.dirname(__file__), "..", "..", ".ci", "docs"))

# A stand-in for `wedgeshift --help` (two commands) and `wedgeshift keys` (two formats).
FAKE_TOOL = textwrap.dedent("""\
    #!/bin/sh
    if [ "$1" = --help ]; then printf 'Usage: tool\\n\\nSubcommands:\\n  run    Run it\\n  keys   Keys\\n'; exit 0; fi
    [ "$1" = keys ] || exit 2
    case "$2" in
      --list) printf 'alpha\\nbeta\\n' ;;
      alpha) printf '# alpha\\n\\n| key |\\n|---|\\n| `a_m` |\\n' ;;
      beta) printf '# beta\\n\\n| key |\\n|---|\\n| `b_s` |\\n' ;;
      *) echo "unknown format $2" >&2; exit 1 ;;
    esac
    """)


class DocsCheck(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = self.tmp.name
        self.write("README.md", """\
            # Tool
            See [the guide](docs/guide.md), [its setup](docs/guide.md#set-up-the-tool-twice),
            [the keys](docs/keys/alpha.md) and [below](#tool). A [site](https://example.org/x).
            `[not a link](nowhere.md)` is code.
            ```
            [nor is this](nowhere.md)
            ```
            """)
        self.write("docs/guide.md", """\
            # Guide
            ## Set up `the tool` (twice)
            ## Set up `the tool` (twice)
            Back to [the README](../README.md) and [the second](#set-up-the-tool-twice-1).
            """)
        self.tool = os.path.join(self.root, "fake_tool")
        with open(self.tool, "w") as f:
            f.write(FAKE_TOOL)
        os.chmod(self.tool, 0o755)
        self.write("docs/commands/run.md", "# run\n")
        self.write("docs/commands/keys.md", "# keys\n")
        for fmt in ("alpha", "beta"):
            out = subprocess.run([self.tool, "keys", fmt], capture_output=True, text=True).stdout
            self.write(f"docs/keys/{fmt}.md", out, dedent=False)

    def tearDown(self):
        self.tmp.cleanup()

    def write(self, rel, text, dedent=True):
        path = os.path.join(self.root, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w", encoding="utf-8") as f:
            f.write(textwrap.dedent(text) if dedent else text)

    def run_check(self, *extra):
        return subprocess.run([sys.executable, CHECK, "--root", self.root, "--tool", self.tool,
                               *extra], capture_output=True, text=True)

    def test_clean_tree_passes(self):
        r = self.run_check()
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("every key table is up to date", r.stdout)

    def test_dead_file_link_fails_naming_page_line_and_target(self):
        with open(os.path.join(self.root, "docs/guide.md"), "a") as f:
            f.write("And [a page](commands/missing.md) that is not there.\n")
        r = self.run_check("--links-only")
        self.assertEqual(r.returncode, 1)
        self.assertIn("docs/guide.md:5: link 'commands/missing.md': "
                      "docs/commands/missing.md does not exist", r.stderr)

    def test_dead_reference_definition_fails(self):
        with open(os.path.join(self.root, "docs/guide.md"), "a") as f:
            f.write("See [the spec][spec].\n\n[spec]: ../spec.md \"The spec\"\n")
        r = self.run_check("--links-only")
        self.assertEqual(r.returncode, 1)
        self.assertIn("docs/guide.md:7: link '../spec.md': spec.md does not exist", r.stderr)

    def test_dead_anchor_fails_with_the_nearest_heading(self):
        with open(os.path.join(self.root, "README.md"), "a") as f:
            f.write("Also [setup](docs/guide.md#set-up-the-tool).\n")
        r = self.run_check("--links-only")
        self.assertEqual(r.returncode, 1)
        self.assertIn("README.md:8: link 'docs/guide.md#set-up-the-tool': no heading "
                      "#set-up-the-tool in docs/guide.md (did you mean #set-up-the-tool-twice?)",
                      r.stderr)

    def test_stale_missing_and_foreign_key_tables_fail(self):
        with open(os.path.join(self.root, "docs/keys/alpha.md"), "a") as f:
            f.write("| `old_key_m` |\n")
        os.remove(os.path.join(self.root, "docs/keys/beta.md"))
        self.write("docs/keys/gamma.md", "# gamma\n")
        r = self.run_check()
        self.assertEqual(r.returncode, 1)
        self.assertIn("docs/keys/alpha.md: out of date with `wedgeshift keys alpha`", r.stderr)
        self.assertIn("-| `old_key_m` |", r.stderr)
        self.assertIn("docs/keys/beta.md: missing", r.stderr)
        self.assertIn("docs/keys/gamma.md: not a format of `wedgeshift keys --list`", r.stderr)

    def test_command_without_a_page_fails(self):
        os.remove(os.path.join(self.root, "docs/commands/run.md"))
        r = self.run_check()
        self.assertEqual(r.returncode, 1)
        self.assertIn("docs/commands/run.md: missing (`wedgeshift run` is a command", r.stderr)

    def test_missing_tool_is_named(self):
        r = subprocess.run([sys.executable, CHECK, "--root", self.root, "--tool",
                            os.path.join(self.root, "no_tool")], capture_output=True, text=True)
        self.assertEqual(r.returncode, 1)
        self.assertIn("no_tool: no such executable", r.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)
