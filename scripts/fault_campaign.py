#!/usr/bin/env python3
"""The fault campaign's table (issue 18): rows in, the table of docs/safety.md out, or checked.

Every campaign test (rostests test/ros/campaign_*.test, gtests of the core) writes one JSON object per row into
$AY_FAULT_CAMPAIGN_DIR as <id>.<backend>.<layout>.json (format: docs/safety.md, "Fault campaign"). This script

  generate  reads the rows and rewrites the table between <!-- fault-campaign:begin --> and
            <!-- fault-campaign:end --> of docs/safety.md (rows of the committed table that this run did not
            produce are kept, so a partial run updates only its own rows; --replace drops them);
  check     fails when a row is malformed, when a row's measured cycles exceed its bound, when a deterministic
            row differs from the committed table, or when a row is not in the table at all (regenerate it);
            a non-deterministic (real time) row is compared without its measured value.

Both exit 1 on a failure and say which row and why. scripts/test.sh runs `check` after the tests.
"""
import argparse
import glob
import json
import os
import re
import sys

BEGIN = "<!-- fault-campaign:begin -->"
END = "<!-- fault-campaign:end -->"
BACKENDS = ("sim", "can")
LAYOUTS = ("one_process", "per_yoke", "nodes", "core")
FIELDS = {  # name -> allowed types
    "id": (str,), "fault": (str,), "backend": (str,), "layout": (str,), "injected": (str,),
    "detected_by": (str,), "cycles_to_zero_torque": (int, type(None)), "bound_cycles": (int,),
    "deterministic": (bool,), "latched": (bool,), "recovery": (str,), "test": (str,),
}
HEADER = ("| id | fault | backend | layout | injected | detected by | cycles to zero torque at the drive (bound) "
          "| latched | recovery | test |")
RULE = "|---|---|---|---|---|---|---|---|---|---|"
ROW_KEY = re.compile(r"^\| `([a-z0-9_]+)` \| .*? \| (sim|can) \| (one_process|per_yoke|nodes|core) \|")
MEASURED_CELL = re.compile(r"^(\S+) \((real time; )?bound \d+\)$")


class RowError(Exception):
    pass


def validate(row, origin):
    for name, types in FIELDS.items():
        if name not in row:
            raise RowError(f"{origin}: field '{name}' missing")
        # bool is an int in Python: a count must not be true/false
        if not isinstance(row[name], types) or (bool not in types and isinstance(row[name], bool)):
            raise RowError(f"{origin}: field '{name}' = {row[name]!r} has the wrong type")
    unknown = sorted(set(row) - set(FIELDS))
    if unknown:
        raise RowError(f"{origin}: unknown field(s) {', '.join(unknown)}")
    if not re.fullmatch(r"[a-z0-9_]+", row["id"]):
        raise RowError(f"{origin}: id '{row['id']}' is not [a-z0-9_]+")
    if row["backend"] not in BACKENDS:
        raise RowError(f"{origin}: backend '{row['backend']}' is not one of {', '.join(BACKENDS)}")
    if row["layout"] not in LAYOUTS:
        raise RowError(f"{origin}: layout '{row['layout']}' is not one of {', '.join(LAYOUTS)}")
    if row["bound_cycles"] < 0 or (row["cycles_to_zero_torque"] is not None and row["cycles_to_zero_torque"] < 0):
        raise RowError(f"{origin}: negative cycles")
    expected = f"{row['id']}.{row['backend']}.{row['layout']}.json"
    if os.path.basename(origin) != expected:
        raise RowError(f"{origin}: the file of this row must be named {expected}")


def read_rows(directory):
    rows = {}
    for path in sorted(glob.glob(os.path.join(directory, "*.json"))):
        try:
            with open(path, encoding="utf-8") as f:
                row = json.load(f)
        except (OSError, ValueError) as e:
            raise RowError(f"{path}: not a JSON object ({e})")
        if not isinstance(row, dict):
            raise RowError(f"{path}: not a JSON object")
        validate(row, path)
        rows[(row["id"], row["backend"], row["layout"])] = row
    return rows


def over_bound(row):
    m = row["cycles_to_zero_torque"]
    return m is not None and m > row["bound_cycles"]


def cell(text):
    return text.replace("|", "\\|").replace("\n", " ")


def measured_cell(row, masked=False):
    m = row["cycles_to_zero_torque"]
    value = "*" if masked else ("–" if m is None else str(m))  # –: the fault never had torque on
    rt = "" if row["deterministic"] else "real time; "
    return f"{value} ({rt}bound {row['bound_cycles']})"


def table_line(row, masked=False):
    cells = [f"`{row['id']}`", cell(row["fault"]), row["backend"], row["layout"], cell(row["injected"]),
             cell(row["detected_by"]), measured_cell(row, masked), "yes" if row["latched"] else "no",
             cell(row["recovery"]), cell(row["test"])]
    return "| " + " | ".join(cells) + " |"


def split_cells(line):
    return [c.strip() for c in re.split(r"(?<!\\)\|", line.strip())[1:-1]]


def mask_line(line):
    """The committed line with its measured value replaced, for a real-time row."""
    cells = split_cells(line)
    m = MEASURED_CELL.match(cells[6]) if len(cells) == 10 else None
    if not m:
        return line
    cells[6] = "* " + cells[6][len(m.group(1)) + 1:]
    return "| " + " | ".join(cells) + " |"


def read_doc(doc):
    with open(doc, encoding="utf-8") as f:
        text = f.read()
    b, e = text.find(BEGIN), text.find(END)
    if b < 0 or e < b:
        raise RowError(f"{doc}: no '{BEGIN}' ... '{END}' section")
    committed = {}
    for line in text[b + len(BEGIN):e].splitlines():
        m = ROW_KEY.match(line)
        if m:
            committed[(m.group(1), m.group(2), m.group(3))] = line
    return text, b, e, committed


def order(key):
    return (key[0], BACKENDS.index(key[1]), LAYOUTS.index(key[2]))


def generate(rows, doc, replace):
    text, b, e, committed = read_doc(doc)
    lines = {} if replace else dict(committed)
    for key, row in rows.items():
        lines[key] = table_line(row)
    body = [HEADER, RULE] + [lines[k] for k in sorted(lines, key=order)]
    new = text[:b + len(BEGIN)] + "\n" + "\n".join(body) + "\n" + text[e:]
    with open(doc, "w", encoding="utf-8") as f:
        f.write(new)
    print(f"fault_campaign: {len(rows)} row(s) from this run, {len(lines)} in the table of {doc}")


def check(rows, doc):
    _, _, _, committed = read_doc(doc)
    failures = []
    for key in sorted(rows, key=order):
        row = rows[key]
        name = ".".join(key)
        if over_bound(row):
            failures.append(f"{name}: {row['cycles_to_zero_torque']} cycles to zero torque, over its bound "
                            f"{row['bound_cycles']} ({row['test']})")
        if key not in committed:
            failures.append(f"{name}: not in the table of {doc} (regenerate it: python3 scripts/fault_campaign.py generate)")
            continue
        if row["deterministic"]:
            if table_line(row) != committed[key]:
                failures.append(f"{name}: differs from the committed table (deterministic row)\n"
                                f"    committed: {committed[key]}\n    this run:  {table_line(row)}")
        elif table_line(row, masked=True) != mask_line(committed[key]):
            failures.append(f"{name}: differs from the committed table beyond its real-time measurement\n"
                            f"    committed: {committed[key]}\n    this run:  {table_line(row)}")
    missing = sorted(set(committed) - set(rows), key=order)
    for key in missing:
        print(f"fault_campaign: note: {'.'.join(key)} is in the table but this run did not produce it")
    for f in failures:
        print(f"fault_campaign: FAILED {f}", file=sys.stderr)
    real_time = [k for k, r in rows.items() if not r["deterministic"]]
    for k in sorted(real_time, key=order):
        r = rows[k]
        print(f"fault_campaign: {'.'.join(k)}: {r['cycles_to_zero_torque']} cycles (real time; bound "
              f"{r['bound_cycles']})")
    print(f"fault_campaign: {len(rows)} row(s) checked against {doc}: "
          f"{'FAILED' if failures else 'ok'} ({len(failures)} failure(s))")
    return not failures


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("mode", choices=("generate", "check"))
    ap.add_argument("--dir", default=os.environ.get("AY_FAULT_CAMPAIGN_DIR",
                                                    os.path.join(root, "build", "test_results", "fault_campaign")),
                    help="the rows (default: $AY_FAULT_CAMPAIGN_DIR, else build/test_results/fault_campaign)")
    ap.add_argument("--doc", default=os.path.join(root, "docs", "safety.md"), help="the document with the table")
    ap.add_argument("--replace", action="store_true", help="generate: drop committed rows this run did not produce")
    args = ap.parse_args()
    try:
        rows = read_rows(args.dir)
        if not rows:
            raise RowError(f"no rows (*.json) in {args.dir}")
        if args.mode == "generate":
            bad = [k for k, r in rows.items() if over_bound(r)]
            for k in bad:
                print(f"fault_campaign: FAILED {'.'.join(k)}: over its bound", file=sys.stderr)
            generate(rows, args.doc, args.replace)
            return 1 if bad else 0
        return 0 if check(rows, args.doc) else 1
    except RowError as e:
        print(f"fault_campaign: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
