// libhelisim_mpi.so: Open MPI behind the CampaignComm interface, the only code that links MPI.
// Loaded by campaign/mpi.cpp only when the process was launched by mpirun.
#include <cstdlib>
#include <memory>

#include <mpi.h>

#include "campaign/runner.h"
#include "sim/errors.h"

namespace helisim::campaign {
namespace {

constexpr int kTagRow = 1;
constexpr int kTagDone = 2;

class MpiComm final : public CampaignComm {
 public:
  MpiComm() {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiComm() override { MPI_Finalize(); }
  int rank() const override { return rank_; }
  int size() const override { return size_; }

  void Broadcast(std::vector<double>* data) override {
    long n = static_cast<long>(data->size());
    MPI_Bcast(&n, 1, MPI_LONG, 0, MPI_COMM_WORLD);
    data->resize(static_cast<size_t>(n));
    if (n > 0) MPI_Bcast(data->data(), static_cast<int>(n), MPI_DOUBLE, 0, MPI_COMM_WORLD);
  }
  void Broadcast(std::vector<long>* data) override {
    long n = static_cast<long>(data->size());
    MPI_Bcast(&n, 1, MPI_LONG, 0, MPI_COMM_WORLD);
    data->resize(static_cast<size_t>(n));
    if (n > 0) MPI_Bcast(data->data(), static_cast<int>(n), MPI_LONG, 0, MPI_COMM_WORLD);
  }
  std::vector<std::vector<double>> Gather(const std::vector<double>& data) override {
    int n = static_cast<int>(data.size());
    std::vector<int> counts(static_cast<size_t>(size_)), displs(static_cast<size_t>(size_));
    MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::vector<double> all;
    if (rank_ == 0) {
      int total = 0;
      for (int r = 0; r < size_; ++r) {
        displs[static_cast<size_t>(r)] = total;
        total += counts[static_cast<size_t>(r)];
      }
      all.resize(static_cast<size_t>(total));
    }
    MPI_Gatherv(data.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, 0, MPI_COMM_WORLD);
    std::vector<std::vector<double>> out;
    if (rank_ == 0)
      for (int r = 0; r < size_; ++r)
        out.emplace_back(all.begin() + displs[static_cast<size_t>(r)],
                         all.begin() + displs[static_cast<size_t>(r)] + counts[static_cast<size_t>(r)]);
    return out;
  }
  void SendRow(const std::string& row) override {
    MPI_Send(row.data(), static_cast<int>(row.size()), MPI_CHAR, 0, kTagRow, MPI_COMM_WORLD);
  }
  void SendDone() override {
    char z = 0;
    MPI_Send(&z, 0, MPI_CHAR, 0, kTagDone, MPI_COMM_WORLD);
  }
  bool Poll(std::string* row, bool* done) override {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (!flag) return false;
    int n = 0;
    MPI_Get_count(&st, MPI_CHAR, &n);
    row->assign(static_cast<size_t>(n), '\0');
    MPI_Recv(row->data(), n, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    *done = st.MPI_TAG == kTagDone;
    return true;
  }
  void Barrier() override { MPI_Barrier(MPI_COMM_WORLD); }

 private:
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace

}  // namespace helisim::campaign

extern "C" void helisim_mpi_start(int* argc, char*** argv, std::unique_ptr<helisim::campaign::CampaignComm>* out) {
  int provided = 0;
  if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
    throw helisim::sim::SetupError("MPI_Init_thread failed");
  if (provided < MPI_THREAD_FUNNELED) {
    MPI_Finalize();
    throw helisim::sim::SetupError("this MPI does not support threads (MPI_THREAD_FUNNELED)");
  }
  *out = std::make_unique<helisim::campaign::MpiComm>();
}

extern "C" void helisim_mpi_abort(int code) { MPI_Abort(MPI_COMM_WORLD, code); }
