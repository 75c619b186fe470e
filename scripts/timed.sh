# Sourced by the experiment scripts. `timed NAME COMMAND...` runs the command and appends
# "NAME rc=STATUS SECONDS s" to $TIMES (the wall times in docs/results.md come from these files).
timed() {
    local name=$1 start rc=0
    shift
    start=$(date +%s)
    "$@" || rc=$?
    mkdir -p "$(dirname "$TIMES")"
    echo "$name rc=$rc $(($(date +%s) - start)) s" >> "$TIMES"
    return $rc
}
