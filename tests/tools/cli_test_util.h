#pragma once
// Shared by the command-line tests: run the built `helisim` binary and read what it wrote.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>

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

}  // namespace helisim::tools::test_util
