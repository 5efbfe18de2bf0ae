#!/usr/bin/env bash
# The layering rules the build enforces (ctest: layering.check). Run from
# anywhere: check_layering.sh [SOURCE_DIR]. Exits 1 and lists every
# violation, one per line as file:line: rule, when any of these fails:
#   1. engine/ includes nothing from study/ or analysis/;
#   2. analysis/ includes nothing from study/ (the study layer hands it a
#      neutral analysis::Dataset, study/dataset);
#   3. only study/store/ calls SQLite or includes its header (the ALLOWED
#      files below, each with its reason, are tests that go behind the
#      store's back on purpose);
#   4. no SQL text outside study/store/ in the product code (engine, common,
#      analysis, study): a string literal that starts with an SQL statement;
#   5. nothing in the tree refers to the folder beside the clone that the
#      project once read its fixtures from (a fresh clone has none).
# The patterns are spelled in pieces so this file does not match itself.
set -u
root="${1:-$(cd "$(dirname "$0")/../.." && pwd)}"
cd "$root" || exit 2

# file -> why it may use SQLite directly
declare -A ALLOWED=(
  [tests/study/support/study_protocol_fixture.hpp]="raw_sql() tampers with a study file behind the store's back (audit and record-check tests)"
  [tests/study/store/crash_safety_test.cpp]="a progress handler kills the process inside a transaction (crash-safety test)"
)

if git -C "$root" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git -C "$root" ls-files --cached --others --exclude-standard)
else
  mapfile -t files < <(find . -path ./.git -prune -o -path './build*' -prune -o -type f -print | sed 's|^\./||')
fi

violations=0
# check RULE PATTERN FILE...: one violation per matching line.
check() {
  local rule="$1" pattern="$2"
  shift 2
  (( $# > 0 )) || return 0
  while IFS=: read -r file line _; do
    echo "$file:$line: $rule"
    violations=$((violations + 1))
  done < <(grep -nIE -- "$pattern" "$@" 2>/dev/null)
}

sql_api='sqlite3''_'
sql_header='<sqlite3''\.h>'
sql_text='"(SELECT|INSERT INTO|UPDATE|DELETE FROM|CREATE (TABLE|VIEW|INDEX|TRIGGER)|DROP (TABLE|VIEW|INDEX|TRIGGER)|PRAGMA|BEGIN|COMMIT|ROLLBACK)( |"|$)'
beside='\.\./''shared'
include_of() { echo '^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"]('"$1"')/'; }

engine=() analysis=() outside_store=() product=() all=()
for f in "${files[@]}"; do
  [[ -f "$f" ]] || continue
  all+=("$f")
  case "$f" in
    engine/*) engine+=("$f") ;;
    analysis/*) analysis+=("$f") ;;
  esac
  [[ "$f" == study/store/* || -n "${ALLOWED[$f]+x}" ]] || outside_store+=("$f")
  if [[ "$f" != study/store/* && "$f" =~ ^(engine|common|analysis|study)/.*\.(cpp|hpp|h|cc|in)$ ]]; then product+=("$f"); fi
done

check "engine/ includes study/ or analysis/" "$(include_of 'study|analysis')" "${engine[@]}"
check "analysis/ includes study/" "$(include_of 'study')" "${analysis[@]}"
check "SQLite used outside study/store/" "$sql_api|$sql_header" "${outside_store[@]}"
check "SQL text outside study/store/" "$sql_text" "${product[@]}"
check "refers to the folder beside the clone (the project carries what it reads)" "$beside" "${all[@]}"

for f in "${!ALLOWED[@]}"; do
  if [[ ! -f "$f" ]]; then
    echo "$f: is allowed to use SQLite but does not exist (remove it from ALLOWED)"
    violations=$((violations + 1))
  fi
done

if (( violations > 0 )); then
  echo "layering check: $violations violation(s)"
  exit 1
fi
echo "layering check: ok (${#all[@]} files)"
