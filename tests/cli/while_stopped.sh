# Sourced by the CLI test scripts that act on a job while it runs.

# lines FILE: its line count, 0 if a job has not made it yet or it was deleted.
lines() { cat "$1" 2> /dev/null | wc -l; }

# when_ready LOG CONDITION COMMAND...: starts COMMAND (a program; its output to LOG) and
# returns once the shell CONDITION holds or COMMAND has ended; its pid is in $pid.
when_ready() {
  local log=$1 condition=$2
  shift 2
  "$@" > "$log" 2>&1 &
  pid=$!
  for _ in $(seq 1 4000); do
    eval "$condition" && break
    kill -0 $pid 2> /dev/null || break
    sleep 0.005
  done
}

# while_stopped LOG CONDITION ACTION COMMAND...: once CONDITION holds, stops COMMAND
# (SIGSTOP: it makes no file meanwhile), evaluates ACTION and lets it go on; returns its exit
# code. CONDITION and ACTION see the caller's variables.
while_stopped() {
  local log=$1 condition=$2 action=$3
  shift 3
  when_ready "$log" "$condition" "$@"
  kill -STOP $pid 2> /dev/null
  eval "$action"
  kill -CONT $pid 2> /dev/null
  wait $pid
}

# interrupt LOG CONDITION SIGNAL COMMAND...: sends SIGNAL to COMMAND once CONDITION holds;
# returns COMMAND's exit code.
interrupt() {
  local log=$1 condition=$2 signal=$3
  shift 3
  when_ready "$log" "$condition" "$@"
  kill -"$signal" $pid 2> /dev/null
  wait $pid
}
