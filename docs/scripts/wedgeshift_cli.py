"""The `wedgeshift` command line as the issue-26 scripts call it (gen_all_shifts.py,
shift_map.py): one place that runs the tool from the repository root and turns a failure into
a one-line exit naming the script and the command."""
import os
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


class Tool:
    def __init__(self, exe, who):
        self.exe = exe   # path of build/app/wedgeshift
        self.who = who   # the calling script's name, for the error line

    def run(self, *args, tolerate=lambda code, stderr: False):
        """The tool's stdout and whether it failed; a failure stops the script unless
        tolerate(exit code, stderr) accepts it."""
        p = subprocess.run([self.exe, *args], cwd=ROOT, capture_output=True, text=True)
        failed = p.returncode != 0
        if failed and not tolerate(p.returncode, p.stderr):
            sys.exit(f"{self.who}: {' '.join(args)}: {p.stderr.strip() or p.stdout.strip()[-500:]}")
        return p.stdout, failed
