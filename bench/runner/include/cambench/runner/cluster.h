// The processes of one job started by Open MPI's `mpirun` (or another MPI launcher), when the build
// has MPI; otherwise, and when not started by a launcher, this process alone. `cambench run` spreads
// its episodes over them (docs/cluster.md).
#pragma once

namespace cambench {

// Joins the job for the lifetime of the object when the process was started by an MPI launcher (its
// environment says so) and the build has MPI; does nothing otherwise. One per process, in main().
class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

bool built_with_mpi();
int process_rank();   // this process's rank in the job: 0 alone
int process_count();  // the job's processes: 1 alone

// Every process of the job calls it at the same point: true when every one passed `ok` true (a step
// that one of them failed stops them all). Alone: `ok`.
bool all_processes_agree(bool ok);

}  // namespace cambench
