#!/usr/bin/env bash
# ctest helper: a job run by one process and by `mpirun -np 2` and `-np 3` gives the same
# exit code and the same outputs (same_outputs.py: bit-identical but for wall times).
#   expect_mpi_same.sh WORMTUNE MPIEXEC WORK_DIR COMMAND [ARGS...]   (no --out)
set -u
wormtune=$1 mpiexec=$2 work=$3
shift 3
here=$(dirname "$0")
rm -rf "$work" && mkdir -p "$work"
"$wormtune" "$@" --out "$work/one" >"$work/one.log" 2>&1
expected=$?
for np in 2 3; do
  "$mpiexec" -np "$np" "$wormtune" "$@" --out "$work/np$np" >"$work/np$np.log" 2>&1
  code=$?
  if [ "$code" -ne "$expected" ]; then
    echo "mpirun -np $np exited $code, one process $expected:"; tail -20 "$work/np$np.log"; exit 1
  fi
  /usr/bin/python3 "$here/same_outputs.py" "$work/one" "$work/np$np" || exit 1
done
echo "mpirun -np 2 and -np 3: the one process's outputs"
