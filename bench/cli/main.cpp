// cambench: the command-line entry point (design §12): the commands are cli_main's. Started by mpirun,
// the process joins the job first (docs/cluster.md).
#include "cambench/cli/main.h"

#include "cambench/runner/cluster.h"

int main(int argc, char** argv) {
  const cambench::MpiSession mpi(&argc, &argv);
  return cambench::cli::main_with_args(argc, argv);
}
