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
#      project once read its fixtures from (a fresh clone has none);
#   6. a study module includes only the modules MAY_INCLUDE below names for
#      it (the same graph as the CMake targets in study/CMakeLists.txt, one
#      static library per module: change both together);
#   7. a module's detail/ headers are its internals: only the module itself
#      (its folder) and its own tests (tests/<its folder>/) include them.
# The patterns are spelled in pieces so this file does not match itself.
set -u
root="${1:-$(cd "$(dirname "$0")/../.." && pwd)}"
cd "$root" || exit 2

# file -> why it may use SQLite directly
declare -A ALLOWED=(
  [tests/study/support/study_protocol_fixture.hpp]="raw_sql() tampers with a study file behind the store's back (audit and record-check tests)"
  [tests/study/store/crash_safety_test.cpp]="a progress handler kills the process inside a transaction (crash-safety test)"
)

# study module -> the modules its files may include (besides itself). A module
# is study/<folder>, or engine, analysis, common; "*" allows everything.
declare -A MAY_INCLUDE=(
  [study/questionnaire]="common"
  [study/protocol]="common engine study/questionnaire"
  [study/store]="common study/protocol"
  [study/enrollment]="common study/store study/protocol"
  [study/session]="common engine study/store study/protocol study/enrollment study/questionnaire"
  [study/export]="common engine study/store study/protocol study/enrollment study/session study/questionnaire study/logger"
  [study/logger]="common engine study/store"
  [study/participants]="common engine study/store study/protocol study/enrollment study/session study/questionnaire study/logger"
  [study/dataset]="common analysis study/store study/protocol"
  [study/benchreport]="common analysis"
  [study/power]="common analysis study/store study/protocol study/enrollment study/participants study/dataset"
  [study/app]="common engine study/questionnaire study/protocol study/store study/enrollment study/session study/logger"
  [study/cli]="*"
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

# module_of PATH: sets $module to the module a file or an included path
# belongs to (no subshell: this runs once per include line).
module_of() {
  case "$1" in
    study/*/*) module="${1#study/}"; module="study/${module%%/*}" ;;
    *) module="${1%%/*}" ;;
  esac
}
project_include='^[[:space:]]*#[[:space:]]*include[[:space:]]*"((common|engine|analysis|study)/[^"]*)"'
sources=()
for f in "${all[@]}"; do
  case "$f" in *.cpp|*.hpp|*.h|*.cc|*.in) sources+=("$f") ;; esac
done
while IFS=: read -r f line text; do
  [[ "$text" =~ $project_include ]] || continue
  inc="${BASH_REMATCH[1]}"
  if [[ "$inc" == */detail/* ]]; then
    owner="${inc%%/detail/*}"
    if [[ "$f" != "$owner"/* && "$f" != tests/"$owner"/* ]]; then
      echo "$f:$line: includes $inc, an internal (detail/) header of $owner/"
      violations=$((violations + 1))
    fi
  fi
  [[ "$f" == study/*/* ]] || continue
  module_of "$f"; from="$module"
  if [[ -z "${MAY_INCLUDE[$from]+x}" ]]; then
    echo "$f:$line: $from has no MAY_INCLUDE entry (a new study module: give it one, and its CMake target)"
    violations=$((violations + 1))
    continue
  fi
  [[ "${MAY_INCLUDE[$from]}" != "*" ]] || continue
  module_of "$inc"; to="$module"
  [[ "$to" == "$from" || " ${MAY_INCLUDE[$from]} " == *" $to "* ]] && continue
  echo "$f:$line: $from includes $to ($inc), which its MAY_INCLUDE entry does not allow"
  violations=$((violations + 1))
done < <(grep -nHE "$project_include" "${sources[@]}" 2>/dev/null)
for m in "${!MAY_INCLUDE[@]}"; do
  if [[ ! -d "$m" ]]; then
    echo "$m: has a MAY_INCLUDE entry but no folder (remove the entry)"
    violations=$((violations + 1))
  fi
done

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
