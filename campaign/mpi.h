#pragma once
/// \file
/// Open MPI for campaigns. MPI is initialised only when the process was launched by mpirun (the
/// environment holds OMPI_COMM_WORLD_SIZE, or PMI_SIZE / PMIX_RANK for other launchers), so a plain
/// `helisim campaign` never touches MPI. Rank 0 writes every file; the other ranks fly their share
/// and send each finished row to rank 0 as it ends.

#include <memory>

#include "campaign/runner.h"

namespace helisim::campaign {

/// True when the environment says this process was started by mpirun.
bool LaunchedByMpirun();

/// MPI_Init_thread (funneled) when LaunchedByMpirun(), else null. The returned object calls
/// MPI_Finalize when destroyed. Throws SetupError if MPI cannot start.
std::unique_ptr<CampaignComm> StartMpiIfLaunched(int* argc, char*** argv);

/// Ends every rank at once (an error on one rank); never returns.
[[noreturn]] void AbortMpi(int code);

}  // namespace helisim::campaign
