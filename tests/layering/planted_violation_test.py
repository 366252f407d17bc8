#!/usr/bin/env python3
"""The order check (.ci/layering) must fail on a planted upward include and a planted upward
link, and pass on the same copy without them: a check that cannot fail is no check. Also a
planted Eigen or Ceres include without core/common/eigen.h, in a library and in a test."""
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CHECK = os.path.join(ROOT, ".ci", "layering")
FOLDERS = ["core", "io", "optim", "calib", "studies", "design", "app", "python", "tests"]


def run(root):
    r = subprocess.run([sys.executable, CHECK, "--root", root], capture_output=True, text=True)
    return r.returncode, r.stdout


def main():
    with tempfile.TemporaryDirectory() as tmp:
        for f in FOLDERS:
            shutil.copytree(os.path.join(ROOT, f), os.path.join(tmp, f),
                            ignore=shutil.ignore_patterns("*.md", "*.js"))
        code, out = run(tmp)
        assert code == 0, "the copy of the tree should pass:\n" + out
        # An include upwards: core/ naming optim/.
        victim = os.path.join(tmp, "core", "common", "error.h")
        with open(victim, "a") as f:
            f.write('\n#include "optim/solver.h"\n')
        code, out = run(tmp)
        assert code == 1 and "core/common/error.h" in out and "optim/" in out, out
        # Peers: calib/ naming optim/ is refused too.
        shutil.copy(os.path.join(ROOT, "core", "common", "error.h"), victim)
        with open(os.path.join(tmp, "calib", "fit.h"), "a") as f:
            f.write('\n#include "optim/solver.h"\n')
        code, out = run(tmp)
        assert code == 1 and "calib/fit.h" in out, out
        shutil.copy(os.path.join(ROOT, "calib", "fit.h"), os.path.join(tmp, "calib", "fit.h"))
        # A link upwards: io linking the studies library.
        with open(os.path.join(tmp, "io", "CMakeLists.txt"), "a") as f:
            f.write("\ntarget_link_libraries(wedgeshift_io PRIVATE wedgeshift_studies)\n")
        code, out = run(tmp)
        assert code == 1 and "wedgeshift_io (io/) links wedgeshift_studies" in out, out
        shutil.copy(os.path.join(ROOT, "io", "CMakeLists.txt"), os.path.join(tmp, "io", "CMakeLists.txt"))
        # Eigen (or Ceres) without the configuration guard, in a library and in a test.
        for rel in (os.path.join("studies", "planted.cc"), os.path.join("tests", "planted_test.cc")):
            with open(os.path.join(tmp, rel), "w") as f:
                f.write("#include <ceres/ceres.h>\n" if rel.startswith("tests") else
                        "#include <Eigen/Dense>\n")
            code, out = run(tmp)
            assert code == 1 and rel in out and "core/common/eigen.h" in out, out
            os.remove(os.path.join(tmp, rel))
        code, out = run(tmp)
        assert code == 0, "the restored copy should pass:\n" + out
    print("layering: the check fails on planted upward includes and links")


if __name__ == "__main__":
    main()
