#pragma once
// Shared by the command-line tests: run the built `helisim` binary and read what it wrote.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace helisim::tools::test_util {

struct Result {
  int code;         ///< exit code (-1 if it did not exit normally)
  std::string out;  ///< stdout and stderr together
};

/// Runs `helisim ARGS` and returns its exit code and combined output.
inline Result Sh(const std::string& args) {
  const std::string cmd = std::string(HELISIM_BINARY) + " " + args + " 2>&1";
  Result r{-1, ""};
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof(buf), p)) > 0) r.out.append(buf, n);
  const int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

/// The whole content of a file ("" if it cannot be read).
inline std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Starts `argv` (argv[0] looked up on PATH; HELISIM_BINARY for helisim) in the background, its
/// stdout to /dev/null and its stderr to `stderr_path`; its pid, for kill() and waitpid().
inline pid_t Spawn(const std::vector<std::string>& argv, const std::string& stderr_path = "/dev/null") {
  const pid_t pid = fork();
  if (pid != 0) return pid;
  freopen("/dev/null", "w", stdout);
  freopen(stderr_path.c_str(), "w", stderr);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  execvp(args[0], args.data());
  _exit(127);
}

/// The data rows of a CSV text (its lines less the header).
inline long CsvRows(const std::string& csv) {
  long n = 0;
  for (char ch : csv) n += ch == '\n';
  return n - 1;
}

/// Waits, at most `timeout`, until the journal of the campaign writing into `out_dir` holds `runs`
/// runs; the number it holds then.
inline long WaitForJournalRuns(const std::string& out_dir, long runs,
                               std::chrono::seconds timeout = std::chrono::seconds(120)) {
  const auto t0 = std::chrono::steady_clock::now();
  long n = 0;
  while (std::chrono::steady_clock::now() - t0 < timeout) {
    n = CsvRows(Slurp(out_dir + "/journal.csv")) - 1;  // less the fingerprint line
    if (n >= runs) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return n;
}

}  // namespace helisim::tools::test_util
