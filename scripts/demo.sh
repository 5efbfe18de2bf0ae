#!/usr/bin/env bash
# The main job, run by `./run.sh demo` after the Release build:
# the furthest real stage of the pipeline on the seed's protocol.
set -euo pipefail
heritage=${1:-build/release/heritage}
cd "$(dirname "$0")/.."
mkdir -p out
rm -f out/demo.db out/demo.db-wal out/demo.db-shm   # the demo always starts afresh

echo "== heritage devices"
"$heritage" devices || true
echo
echo "== heritage study init (protocols/paper-replication.json -> out/demo.db)"
"$heritage" study init --protocol protocols/paper-replication.json --db out/demo.db
