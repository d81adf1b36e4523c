"""Reading a `cambench run` folder's episodes.csv (and the other CSVs) for the analysis scripts,
strictly: a missing file or column, a truncated row or a field that is not a number ends the script
with a message naming the file, the line and the field, so that no table is drawn from half a
file."""
import csv
import os
import sys


def _fail(message):
    sys.exit(f"{os.path.basename(sys.argv[0])}: {message}")


def read_table(path, unfinished_hint):
    """The rows of a CSV file as dicts; a missing file ends the script, saying `unfinished_hint`
    (what should have written it)."""
    if not os.path.isfile(path):
        _fail(f"{path} does not exist ({unfinished_hint})")
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def number(row, column, path):
    """row[column] as a float, or the script ends naming the file and the field."""
    try:
        return float(row[column])
    except (KeyError, TypeError, ValueError):
        _fail(f"{path}: field {column}: '{row.get(column)}' is not a number")


def read_episodes(path, fields):
    """{policy: {(scenario_id, seed): {field: value}}} of the file's ok episodes, each field of
    `fields` ({name: parse}, e.g. {"return": float}) parsed."""
    required = ("policy", "scenario_id", "seed", "status") + tuple(fields)
    by_policy = {}
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        missing = [c for c in required if c not in (reader.fieldnames or [])]
        if missing:
            _fail(f"{path}: no column {missing[0]} (a cambench episodes.csv?)")
        for r in reader:
            where = f"{path}:{reader.line_num}"
            short = [c for c in reader.fieldnames if r[c] is None]
            if short or None in r:
                _fail(f"{where}: " + (f"field {short[0]}: missing (a truncated row?)" if short
                                      else "more fields than the header"))
            if r["status"] != "ok":
                continue
            values = {}
            for name, parse in fields.items():
                try:
                    values[name] = parse(r[name])
                except ValueError:
                    _fail(f"{where}: field {name}: '{r[name]}' is not a number")
            by_policy.setdefault(r["policy"], {})[(r["scenario_id"], r["seed"])] = values
    return by_policy
