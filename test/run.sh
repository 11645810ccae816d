#!/usr/bin/env bash
# The whole test suite of `make test` (Makefile), on the installed package, in three phases
# laid out for a 2-core machine. The CPU-bound jobs that no test's timing depends on run
# beside the others under `nice -n 19`, so that they only take the CPU time the others
# leave; a job's output goes to a log that is printed when it ends.
#   1. the model's kernels compiled into the install (buoy_mooring_ros.warm_up), beside
#      the model tier as plain Python (NUMBA_DISABLE_JIT=1, numba's switch: the same code
#      uncompiled; without the tests marked needs_jit or slow);
#   2. the tests marked wall_clock (the node's rates and answer times against the wall
#      clock, under floods that keep a core busy) by themselves, beside the linters;
#   3. every other test on WORKERS pytest-xdist workers (whole modules to a worker, in
#      conftest.py's order: the node tier first, the short model tests last), beside the
#      rest of the packaging tier (pip, colcon and numba compiling in fresh installs).
# The test tiers are markers of setup.cfg that every module sets (test/conftest.py).
# Usage: test/run.sh BIN WORKERS PURE_PYTHON PARAMS (the venv's bin/, the number of xdist
# workers, 1 to run the plain-Python phase or 0 to skip it, the warm-up's parameter file).
# Exit status 0 when every job passed, else 1 (each failed job is named at the end).
set -uo pipefail

bin=$1
workers=$2
pure_python=$3
params=$4
logs=$(mktemp -d)
failed=()
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$logs"' EXIT

# start NAME COMMAND...: run COMMAND niced in the background, its output into NAME's log.
start() {
    local name=$1
    shift
    nice -n 19 "$@" >"$logs/$name.log" 2>&1 &
    eval "pid_$name=$!"
}

# finish NAME: wait for NAME's job, print its log, remember it if it failed.
finish() {
    local name=$1 pid status
    eval "pid=\$pid_$name"
    wait "$pid"
    status=$?
    echo "---- $name (exit status $status):"
    cat "$logs/$name.log"
    [ "$status" = 0 ] || failed+=("$name")
}

# run NAME COMMAND...: run COMMAND in the foreground, remember it if it failed.
run() {
    local name=$1
    shift
    echo "---- $name:"
    "$@" || failed+=("$name")
}

pytest=("$bin/pytest" test/ -p no:cacheprovider)

if [ "$pure_python" = 1 ]; then
    start plain_python env NUMBA_DISABLE_JIT=1 "${pytest[@]}" -q \
        -m 'model and not slow and not needs_jit'
fi
run warm_up "$bin/python" -P -m buoy_mooring_ros.warm_up "$params"
if [ "${#failed[@]}" != 0 ]; then
    echo "the kernels did not compile: the tests are not run" >&2
    exit 1
fi
if [ "$pure_python" = 1 ]; then
    finish plain_python
fi

start linters "${pytest[@]}" -q -m linter
run wall_clock "${pytest[@]}" -m wall_clock
finish linters

start packaging "${pytest[@]}" --durations=10 -m 'packaging and not linter'
run parallel "$bin/pytest" test/ -n "$workers" --dist loadfile --no-loadscope-reorder \
    --durations=15 -m 'not packaging and not wall_clock'
finish packaging

if [ "${#failed[@]}" != 0 ]; then
    echo "failed: ${failed[*]}" >&2
    exit 1
fi
