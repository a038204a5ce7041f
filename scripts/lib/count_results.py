#!/usr/bin/env python3
"""Counts test cases in catkin's JUnit XML results and prints 'tests: N passed, N failed, N skipped'."""
import pathlib
import sys
import xml.etree.ElementTree as ET

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "build/test_results")
passed = failed = skipped = 0
for xml in sorted(root.rglob("*.xml")):
    try:
        tree = ET.parse(xml)
    except ET.ParseError:
        failed += 1  # an unreadable result file is a failure, not silence
        continue
    for case in tree.iter("testcase"):
        if case.find("failure") is not None or case.find("error") is not None:
            failed += 1
        elif case.find("skipped") is not None:
            skipped += 1
        else:
            passed += 1
if passed + failed == 0:
    print("tests: no test results found in", root, file=sys.stderr)
    sys.exit(1)
print(f"tests: {passed} passed, {failed} failed, {skipped} skipped")
