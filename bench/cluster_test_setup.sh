# Sourced by the MPI test (cluster_test.sh) with its arguments
# CAMBENCH MPIEXEC: the binary's absolute path, the launcher (skips with 77 without it), a scratch
# folder removed at exit as the working directory, fail(), and job N ARGS... to start an MPI job.
set -euo pipefail
cambench=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
mpiexec=${2:-mpirun}
command -v "$mpiexec" >/dev/null || { echo "no $mpiexec: skipped"; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
fail() { echo "FAILED: $*"; exit 1; }
# CI runs as root on 2 cores; containers often forbid the cross-memory attach of Open MPI's vader.
export OMPI_MCA_btl_vader_single_copy_mechanism=none
job() { timeout 1200 "$mpiexec" --allow-run-as-root --oversubscribe -np "$@"; }
