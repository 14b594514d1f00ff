# Sourced by the CLI test scripts that change a job's output under it while it runs.
# while_stopped LOG CONDITION ACTION COMMAND...: runs COMMAND (its output to LOG); once the
# shell CONDITION holds, stops it (SIGSTOP: it makes no file meanwhile), evaluates ACTION
# and lets it go on; returns its exit code. CONDITION and ACTION see the caller's variables.
while_stopped() {
  local log=$1 condition=$2 action=$3
  shift 3
  "$@" > "$log" 2>&1 &
  local pid=$!
  for _ in $(seq 1 4000); do
    eval "$condition" && break
    kill -0 $pid 2> /dev/null || break
    sleep 0.005
  done
  kill -STOP $pid 2> /dev/null
  eval "$action"
  kill -CONT $pid 2> /dev/null
  wait $pid
}
