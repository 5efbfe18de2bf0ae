#!/usr/bin/python3
"""Validates every shipped protocol, scene and reported-summaries file against its JSON Schema.

Run with Debian's python3 (python3-jsonschema). Usage:
  validate_schemas.py REPO_ROOT
Exits non-zero, naming the file and the failing JSON pointer, on the first
invalid file; also checks that each schema itself is a valid draft-2020-12
schema and that a known-bad document is rejected, so the test can fail.
"""
import json
import pathlib
import sys

import jsonschema


def load(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def validator(schema_path):
    schema = load(schema_path)
    cls = jsonschema.validators.validator_for(schema)
    cls.check_schema(schema)
    return cls(schema)


def check_dir(v, files, label):
    count = 0
    for path in sorted(files):
        errors = sorted(v.iter_errors(load(path)), key=lambda e: list(e.absolute_path))
        if errors:
            e = errors[0]
            pointer = "/" + "/".join(str(p) for p in e.absolute_path)
            print(f"{path}:{pointer}: {e.message}")
            sys.exit(1)
        count += 1
    if count == 0:
        print(f"no {label} files found")
        sys.exit(1)
    print(f"{count} {label} file(s) valid")
    return count


def main():
    root = pathlib.Path(sys.argv[1])
    protocol_v = validator(root / "data_schema/protocol.schema.json")
    check_dir(protocol_v, (root / "protocols").glob("*.json"), "protocol")
    # The schema must reject a broken protocol, or this test proves nothing.
    bad = load(root / "protocols/paper-replication.json")
    bad["design"]["target_n"] = "120"
    if protocol_v.is_valid(bad):
        print("protocol schema accepted a string target_n")
        sys.exit(1)
    scene_schema = root / "data_schema/scene.schema.json"
    if scene_schema.exists():
        check_dir(validator(scene_schema), (root / "protocols/scenes").glob("*.json"), "scene")
    reported_v = validator(root / "data_schema/reported-summaries.schema.json")
    check_dir(reported_v, (root / "protocols/reported").glob("*.json"), "reported-summaries")
    bad = load(root / "protocols/reported/paper-replication.json")
    bad["replication_claims"][0]["source"] = "calibrated"
    if reported_v.is_valid(bad):
        print("reported-summaries schema accepted a source that is neither emergent nor set:<parameter>")
        sys.exit(1)
    print("schemas ok")


if __name__ == "__main__":
    main()
