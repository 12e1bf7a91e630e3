#!/usr/bin/env bash
# The result store as a user meets it: an interrupted (SIGINT) or killed (SIGKILL) sweep
# resumes to exactly the store of an uninterrupted run; a failing point is stored as failed
# while the others complete; a store of another scenario is refused and left as it was.
#   check_store.sh NCSMAC SCENARIO WORKDIR
set -euo pipefail
ncsmac=$1 scenario=$2 work=$3
# Runs of 20 s (not the file's 5 s) leave time to stop a run half-way on a fast machine.
longer=(--set run.duration_s=20)
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
csv() { "$ncsmac" report "$1" --csv repetitions && "$ncsmac" report "$1" --csv loops; }

"$ncsmac" run "$scenario" "${longer[@]}" --db "$work/whole.sqlite" --quiet > "$work/whole.txt"
grep -q "6 points, 6 done, 0 failed" "$work/whole.txt" || fail "uninterrupted run: $(cat "$work/whole.txt")"

for signal in INT KILL; do
  db="$work/stopped_$signal.sqlite"
  set +e
  "$ncsmac" run "$scenario" "${longer[@]}" --db "$db" --threads 1 > /dev/null 2> "$work/stopped_$signal.err" &
  pid=$!
  # Stop it once some repetitions are stored but not all.
  for _ in $(seq 1 200); do
    n=$(/usr/bin/python3 -c "import sqlite3,sys; print(sqlite3.connect(sys.argv[1]).execute('select count(*) from repetitions').fetchone()[0])" "$db" 2>/dev/null || echo 0)
    [ "$n" -ge 3 ] && break
    sleep 0.02
  done
  kill -s "$signal" "$pid"
  wait "$pid"; status=$?
  set -e
  if [ "$signal" = INT ]; then
    [ "$status" -eq 130 ] || fail "SIGINT: exit status $status, expected 130"
    grep -q "Run the same command again to resume" "$work/stopped_INT.err" || fail "SIGINT: no resume hint"
  fi
  stored=$(/usr/bin/python3 -c "import sqlite3,sys; print(sqlite3.connect(sys.argv[1]).execute('select count(*) from repetitions').fetchone()[0])" "$db")
  [ "$stored" -lt 180 ] || fail "$signal came too late to test a resume ($stored of 180 stored)"
  "$ncsmac" run "$scenario" "${longer[@]}" --db "$db" > /dev/null 2> "$work/resumed_$signal.err"
  grep -q "resuming; $stored repetitions are stored" "$work/resumed_$signal.err" || fail "$signal: $(cat "$work/resumed_$signal.err")"
  cmp <(csv "$work/whole.sqlite") <(csv "$db") || fail "$signal: the resumed store differs from the uninterrupted one"
  echo "$signal after $stored of 180 repetitions: resumed store identical"
done

# One bad point: recorded as failed with its error, the others done, exit status 1.
set +e
"$ncsmac" run "$scenario" "${longer[@]}" --set 'sweep.protocol.name=["round_robin", "token_ring"]' --db "$work/failed.sqlite" \
  --quiet > "$work/failed.txt" 2> "$work/failed.err"
status=$?
set -e
[ "$status" -eq 1 ] || fail "a failed point: exit status $status, expected 1"
grep -q "4 points, 2 done, 2 failed" "$work/failed.txt" || fail "failed point report: $(cat "$work/failed.txt")"
grep -q 'unknown protocol "token_ring"' "$work/failed.txt" || fail "the failed point's error is not in the report"

# Another scenario's store is refused and not touched.
before=$(csv "$work/whole.sqlite" | md5sum)
set +e
"$ncsmac" run "$scenario" "${longer[@]}" --set run.seed=4 --db "$work/whole.sqlite" > /dev/null 2> "$work/other.err"
status=$?
set -e
[ "$status" -ne 0 ] || fail "a store of another scenario was accepted"
grep -q "holds results of a different scenario" "$work/other.err" || fail "refusal: $(cat "$work/other.err")"
[ "$before" = "$(csv "$work/whole.sqlite" | md5sum)" ] || fail "the refused store changed"
echo "all store checks passed"
