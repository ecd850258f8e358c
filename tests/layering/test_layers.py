#!/usr/bin/env python3
"""The layering check (check_layers.py) on the real tree, and on small trees
with a deliberate violation of each rule, which it must catch."""
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check_layers  # noqa: E402


def tree(files):
    """A temporary tree with `files` ({relative path: text})."""
    root = tempfile.mkdtemp(prefix="plumb-layers-")
    for rel, text in files.items():
        path = os.path.join(root, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(text)
    return root


CLEAN = {
    "include/plumb/core/angles.hpp": "#pragma once\n",
    "src/core/angles.cpp": "#include <plumb/core/angles.hpp>\n#include \"core/vector_math.hpp\"\n",
    "src/core/vector_math.hpp": "#pragma once\n",
    "include/plumb/io/csv.hpp": "#pragma once\n#include <plumb/core/angles.hpp>\n",
    "src/io/csv.cpp": "#include <plumb/io/csv.hpp>\n",
    "include/plumb/report/report.hpp": "#pragma once\n#include <plumb/io/csv.hpp>\n",
}

CASES = [
    ("a clean tree passes", {}, None),
    ("core including io is caught",
     {"src/core/angles.cpp": "#include <plumb/core/angles.hpp>\n#include <plumb/io/csv.hpp>\n"},
     "src/core/angles.cpp:2: core includes plumb/io/csv.hpp, of io, a library above it"),
    ("io including sim is caught",
     {"src/io/csv.cpp": "#include <plumb/io/csv.hpp>\n#include <plumb/sim/simulate.hpp>\n",
      "include/plumb/sim/simulate.hpp": "#pragma once\n"},
     "src/io/csv.cpp:2: io includes plumb/sim/simulate.hpp, of sim, a library above it"),
    ("a private header of a library above is caught",
     {"src/core/angles.cpp": "#include <plumb/core/angles.hpp>\n#include \"report/report_detail.hpp\"\n",
      "src/report/report_detail.hpp": "#pragma once\n"},
     "src/core/angles.cpp:2: core includes report/report_detail.hpp, of report, a library above it"),
    ("a public header including a private one is caught",
     {"include/plumb/core/angles.hpp": "#pragma once\n#include \"core/vector_math.hpp\"\n"},
     "include/plumb/core/angles.hpp:2: the public header includes the private header \"core/vector_math.hpp\""),
    ("an include cycle between two concepts is caught",
     {"src/core/angles.cpp": "#include <plumb/core/angles.hpp>\n#include <plumb/core/node_grid.hpp>\n",
      "include/plumb/core/node_grid.hpp": "#pragma once\n",
      "src/core/node_grid.cpp": "#include <plumb/core/node_grid.hpp>\n#include <plumb/core/angles.hpp>\n"},
     "include cycle between concepts: core/angles -> core/node_grid"),
    ("a header outside the four libraries is caught",
     {"src/io/csv.cpp": "#include <plumb/io/csv.hpp>\n#include <plumb/csv_blocks.hpp>\n"},
     "src/io/csv.cpp:2: includes <plumb/csv_blocks.hpp>, which is in no library"),
    ("a subfolder of a library is caught",
     {"src/core/more/x.cpp": "\n"},
     "src/core/more: a subfolder of a library"),
]


def main():
    passed = failed = 0
    real_root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..")
    faults = check_layers.check(real_root)
    if faults:
        failed += 1
        print("FAIL the project's own tree:\n  " + "\n  ".join(faults))
    else:
        passed += 1
        print("ok   the project's own tree follows the layering")
    for name, change, expected in CASES:
        files = dict(CLEAN)
        files.update(change)
        faults = check_layers.check(tree(files))
        ok = (not faults) if expected is None else any(f.startswith(expected) for f in faults)
        if ok:
            passed += 1
            print(f"ok   {name}" + (f": {next(f for f in faults if f.startswith(expected))}" if expected else ""))
        else:
            failed += 1
            print(f"FAIL {name}: expected {expected!r}, got {faults!r}")
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
