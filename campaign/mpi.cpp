#include "campaign/mpi.h"

#include <cstdlib>

#include "common/module.h"

namespace helisim::campaign {

// MPI itself is the shared module libhelisim_mpi.so (campaign/mpi_module.cpp), loaded only under
// mpirun: a process that is not an MPI rank never loads Open MPI.

bool LaunchedByMpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr ||
         std::getenv("PMIX_RANK") != nullptr;
}

std::unique_ptr<CampaignComm> StartMpiIfLaunched(int* argc, char*** argv) {
  if (!LaunchedByMpirun()) return nullptr;
  using StartFn = void (*)(int*, char***, std::unique_ptr<CampaignComm>*);
  // Open MPI loads plugins of its own that expect its symbols in the global scope
  const auto start = reinterpret_cast<StartFn>(common::ModuleSymbol("mpi", "helisim_mpi_start", true));
  std::unique_ptr<CampaignComm> comm;
  start(argc, argv, &comm);
  return comm;
}

void AbortMpi(int code) {
  using AbortFn = void (*)(int);
  try {
    reinterpret_cast<AbortFn>(common::ModuleSymbol("mpi", "helisim_mpi_abort", true))(code);
  } catch (...) {
  }
  std::abort();
}

}  // namespace helisim::campaign
