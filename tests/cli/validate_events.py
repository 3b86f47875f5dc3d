#!/usr/bin/python3
"""Checks JSON Lines files against docs/events.schema.json (Debian python3-jsonschema).

usage: validate_events.py SCHEMA FILE[:KIND,KIND...]...
Every line of every FILE must be one valid event; the KINDs listed after a file must each appear in
it at least once (so a run that printed nothing, or only errors, does not pass by being empty).
"""
import json
import sys

import jsonschema


def main(argv):
    schema = json.load(open(argv[1]))
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    failures = 0
    for spec in argv[2:]:
        path, _, kinds = spec.partition(":")
        seen = set()
        with open(path, encoding="utf-8") as f:
            for number, line in enumerate(f, 1):
                try:
                    event = json.loads(line)
                except json.JSONDecodeError as e:
                    print(f"{path}:{number}: not JSON: {e}: {line.rstrip()}")
                    failures += 1
                    continue
                errors = sorted(validator.iter_errors(event), key=lambda e: e.path)
                for error in errors:
                    print(f"{path}:{number}: {error.message} at {list(error.absolute_path)}")
                failures += len(errors)
                seen.add(event.get("event"))
        for kind in filter(None, kinds.split(",")):
            if kind not in seen:
                print(f"{path}: no '{kind}' event (saw {sorted(map(str, seen))})")
                failures += 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
