#!/usr/bin/env bash
# Every path argument is checked before use, each fault with its own message naming the path
# and the option, and exit status 2 (issue 18): the scenario of `run`, `--db`, `--trace`,
# and `report`'s store.
#   check_paths.sh NCSMAC SCENARIO WORKDIR
set -uo pipefail
ncsmac=$1 scenario=$2 work=$3
rm -rf "$work" && mkdir -p "$work/folder"
failures=0
# expect MESSAGE ARGS...: ncsmac ARGS exits 2 and prints MESSAGE (a fixed string).
expect() {
  local message=$1; shift
  local err status
  err=$("$ncsmac" "$@" 2>&1 >/dev/null); status=$?
  if [ "$status" -ne 2 ] || ! grep -qF -- "$message" <<<"$err"; then
    echo "FAIL: ncsmac $*: status $status, expected 2 and \"$message\"; got: $err" >&2
    failures=$((failures + 1))
  else
    echo "ok: $message"
  fi
}
point=(--set network.loops=2 --set protocol.name=pmef --set run.repetitions=1 --set run.duration_s=1
       --set run.evaluation_first_step=11 --set run.evaluation_last_step=90 --quiet)
store="$work/store.sqlite"
"$ncsmac" run "$scenario" "${point[@]}" --db "$store" > /dev/null || { echo "FAIL: no store made" >&2; exit 1; }
printf 'not a store\n' > "$work/text.sqlite"
printf 'a\0binary\0file' > "$work/binary.toml"
: > "$work/empty.sqlite"
cp "$scenario" "$work/scenario.toml"

expect "$work/missing.toml: scenario: no such file" run "$work/missing.toml"
expect "$work/folder: scenario: is a directory, not a scenario file (TOML)" run "$work/folder"
expect "$store: scenario: is an SQLite database (a result store?), not a scenario file" run "$store"
expect "$work/binary.toml: scenario: is a binary file, not a scenario file (TOML text)" run "$work/binary.toml"
expect "/dev/null: scenario: is not a regular file" run /dev/null
expect "$work/folder: --db: is a directory, not a result store" run "$scenario" "${point[@]}" --db "$work/folder"
expect "$work/scenario.toml: --db: is a TOML file (a scenario?), not a result store" run "$scenario" "${point[@]}" --db "$work/scenario.toml"
expect "$work/text.sqlite: --db: is not an SQLite database" run "$scenario" "${point[@]}" --db "$work/text.sqlite"
expect "$work/scenario.toml/x.sqlite: --db: $work/scenario.toml is not a folder" run "$scenario" "${point[@]}" --db "$work/scenario.toml/x.sqlite"
expect "$work/folder: --trace: is a directory, not a trace file (CSV)" run "$scenario" "${point[@]}" --set run.trace_loops=[1] --trace "$work/folder"
expect "$work/nowhere/t.csv: --trace: its folder $work/nowhere does not exist" run "$scenario" "${point[@]}" --set run.trace_loops=[1] --trace "$work/nowhere/t.csv"
expect "$store: --trace: is an SQLite database (a result store?); the trace would overwrite it" run "$scenario" "${point[@]}" --set run.trace_loops=[1] --trace "$store"
expect "$work/missing.sqlite: store: no such file" report "$work/missing.sqlite"
expect "$work/folder: store: is a directory, not a result store" report "$work/folder"
expect "$work/empty.sqlite: store: is empty, not a result store" report "$work/empty.sqlite"
expect "$work/text.sqlite: store: is not an SQLite database" report "$work/text.sqlite"
expect "$work/scenario.toml: store: is a TOML file (a scenario?), not a result store" report "$work/scenario.toml"
if [ "$(id -u)" -eq 0 ]; then
  echo "skipped: unreadable files (root reads every file)"
else
  cp "$scenario" "$work/unreadable.toml" && chmod 000 "$work/unreadable.toml"
  expect "$work/unreadable.toml: scenario: cannot be read (permission denied)" run "$work/unreadable.toml"
  cp "$store" "$work/unreadable.sqlite" && chmod 000 "$work/unreadable.sqlite"
  expect "$work/unreadable.sqlite: store: cannot be read (permission denied)" report "$work/unreadable.sqlite"
  expect "$work/unreadable.sqlite: --db: cannot be read and written (permission denied)" run "$scenario" "${point[@]}" --db "$work/unreadable.sqlite"
fi
# A trace to a pipe is fine, and a good store is still read.
"$ncsmac" run "$scenario" "${point[@]}" --set run.trace_loops=[1] --trace /dev/stdout | cat > "$work/piped.txt"
grep -q "^repetition,loop,step" "$work/piped.txt" || { echo "FAIL: --trace /dev/stdout" >&2; failures=$((failures + 1)); }
"$ncsmac" report "$store" > /dev/null || { echo "FAIL: report of a good store" >&2; failures=$((failures + 1)); }
[ "$failures" -eq 0 ] && echo "all path checks passed"
exit "$failures"
