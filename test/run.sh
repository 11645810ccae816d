#!/usr/bin/env bash
# The whole test suite of `make test` (Makefile), on the installed package, laid out for
# a 2-core machine. The jobs that no test's timing depends on run in the background,
# niced, so that the node's tests keep their share of the CPU; each one's output goes to a
# log that is printed when it has ended. The packaging jobs are the longest path of the
# run and get `nice -n 5` (at 19 the busy xdist workers starved them: the colcon build
# took 391 s instead of about 80 s); the plain-Python and linter jobs fit in the gaps
# (`nice -n 19`).
#   1. in the background from the start, three jobs: the packaging tier's slow test
#      (`make run` from a fresh clone), the rest of that tier without the linters (colcon
#      and pip builds: both compile the model in a fresh install, minutes, mostly CPU),
#      and the model tier as plain Python (NUMBA_DISABLE_JIT=1, numba's switch: the same
#      code uncompiled; without the tests marked needs_jit or slow);
#   2. the model's kernels compiled into the install (buoy_mooring_ros.warm_up), then every
#      test of the node, simulation and model tiers on WORKERS pytest-xdist workers (whole
#      modules to a worker, in test/conftest.py's order: the node tier, which waits on
#      processes, first, the short model tests last), except those marked wall_clock;
#   3. once all that has ended, the tests marked wall_clock (the node's rates, answer
#      times and paced integration against the wall clock, which the machine's load
#      changes) by themselves, beside the linters (one process, niced).
# The tiers are markers of setup.cfg that every test module sets (test/conftest.py).
# No job writes into the repository (no .pytest_cache): the colcon test checks that its
# build leaves the source tree as it was.
# Usage: test/run.sh BIN WORKERS PURE_PYTHON PARAMS (the venv's bin/, the number of xdist
# workers, 1 to run the plain-Python tests or 0 to skip them, the warm-up's parameter file).
# Exit status 0 when every job passed, else 1 (the failed jobs are named at the end).
set -uo pipefail

bin=$1
workers=$2
pure_python=$3
params=$4
logs=$(mktemp -d)
failed=()
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$logs"' EXIT

# start NAME NICENESS COMMAND...: run COMMAND in the background at NICENESS, its output
# into NAME's log.
start() {
    local name=$1 niceness=$2
    shift 2
    nice -n "$niceness" "$@" >"$logs/$name.log" 2>&1 &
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

start make_run 5 "${pytest[@]}" -m 'packaging and slow'
start packaging 5 "${pytest[@]}" --durations=10 -m 'packaging and not slow and not linter'
if [ "$pure_python" = 1 ]; then
    start plain_python 19 env NUMBA_DISABLE_JIT=1 "${pytest[@]}" -q \
        -m 'model and not slow and not needs_jit'
fi
run warm_up "$bin/python" -P -m buoy_mooring_ros.warm_up "$params"
if [ "${#failed[@]}" = 0 ]; then
    run parallel "${pytest[@]}" -n "$workers" --dist loadfile --no-loadscope-reorder \
        --durations=15 -m 'not packaging and not wall_clock'
fi
if [ "$pure_python" = 1 ]; then
    finish plain_python
fi
finish make_run
finish packaging

start linters 19 "${pytest[@]}" -q -m linter
run wall_clock "${pytest[@]}" -m wall_clock
finish linters

if [ "${#failed[@]}" != 0 ]; then
    echo "failed: ${failed[*]}" >&2
    exit 1
fi
