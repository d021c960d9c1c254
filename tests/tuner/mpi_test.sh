#!/usr/bin/env bash
# MPI end to end: the same evaluation and the same small tuning run in one process and under
# `mpirun -np 2` (one and two OpenMP threads per process; the evaluation also with 3 processes)
# give the same statistics and the same header, bit for bit. Usage: mpi_test.sh TVC_TUNE_BINARY MPIEXEC
set -uo pipefail
tool=$1
mpiexec=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
# Two processes on this machine whatever its core count; as root where CI runs as root; shared
# memory without the cross-memory-attach that containers often forbid.
mpi=("$mpiexec" -np 2 --oversubscribe)
[[ $(id -u) -eq 0 ]] && mpi+=(--allow-run-as-root)
export OMPI_MCA_btl_vader_single_copy_mechanism=none OMPI_MCA_rmaps_base_oversubscribe=1

eval_args=(evaluate --flights 13 --seed 5 --stop apogee)  # 13: an uneven split over 2 processes
"$tool" "${eval_args[@]}" --threads 2 --report "$work/one.json" >"$work/one.txt" ||
  fail "evaluate in one process"
for t in 1 2; do
  "${mpi[@]}" "$tool" "${eval_args[@]}" --threads "$t" --report "$work/mpi$t.json" \
    >"$work/mpi$t.txt" 2>"$work/mpi$t.err" || fail "evaluate under mpirun -np 2 ($t threads): $(tail -3 "$work/mpi$t.err")"
  /usr/bin/python3 - "$work/one.json" "$work/mpi$t.json" <<'PY' || fail "statistics differ with 2 processes x $t threads"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
for r in (a, b):  # wall-clock figures differ by nature
    r.pop("seconds"); r.pop("flights_per_s")
assert a == b, (a, b)
PY
  # Process 0 alone prints: one summary, not two.
  [[ $(grep -c "flights of" "$work/mpi$t.txt") -eq 1 ]] || fail "not exactly one summary printed"
done
# Three processes on two cores: the on-demand dealing with more than one process asking.
"$mpiexec" -np 3 --oversubscribe $([[ $(id -u) -eq 0 ]] && echo --allow-run-as-root) "$tool" \
  "${eval_args[@]}" --threads 1 --report "$work/mpi3.json" >/dev/null 2>"$work/mpi3.err" ||
  fail "evaluate under mpirun -np 3: $(tail -3 "$work/mpi3.err")"
/usr/bin/python3 - "$work/one.json" "$work/mpi3.json" <<'PY' || fail "statistics differ with 3 processes"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
for r in (a, b):
    r.pop("seconds"); r.pop("flights_per_s")
assert a == b, (a, b)
PY

tune_args=(--flights 5 --validation-flights 3 --max-evals 8 --seed 3 --force)
# (--force writes the winner; the exit status is 3 when it validates worse than the start.)
"$tool" "${tune_args[@]}" --threads 1 --out "$work/one.h" >"$work/tune1.txt" 2>&1
rc_one=$?
"${mpi[@]}" "$tool" "${tune_args[@]}" --threads 1 --out "$work/mpi.h" >"$work/tune2.txt" 2>&1
rc_mpi=$?
[[ -s "$work/one.h" && -s "$work/mpi.h" ]] || fail "tuning wrote no header: $(tail -3 "$work/tune2.txt")"
[[ $rc_one -eq $rc_mpi ]] || fail "tuning exit status $rc_one in one process, $rc_mpi under mpirun"
cmp -s "$work/one.h" "$work/mpi.h" || fail "the header differs under mpirun -np 2"

# Bad input under mpirun: exit status 2 from the job, the message on stderr, no output.
"${mpi[@]}" "$tool" evaluate --flights 0 --report "$work/bad.json" >/dev/null 2>"$work/bad.err"
rc=$?
[[ $rc -ne 0 ]] || fail "bad input under mpirun exited 0"
grep -q -- "--flights must be at least 1" "$work/bad.err" || fail "no message for bad input under mpirun"
[[ -e "$work/bad.json" ]] && fail "bad input under mpirun wrote a report"

if ((failures)); then
  echo "$failures failure(s)"
  exit 1
fi
echo "mpi_test: all checks passed"
