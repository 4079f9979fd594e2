#include "common/module.h"

#include <cstdlib>
#include <map>
#include <mutex>
#include <vector>

#include <dlfcn.h>
#include <unistd.h>

#include "common/errors.h"

namespace helisim::common {
namespace {

std::string ExecutableDir() {
  std::vector<char> buf(4096);
  const ssize_t n = readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  if (n <= 0) return {};
  std::string path(buf.data(), static_cast<size_t>(n));
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash);
}

std::vector<std::string> SearchDirs() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("HELISIM_MODULE_DIR"); env && *env) dirs.emplace_back(env);
  const std::string exe = ExecutableDir();
  if (!exe.empty()) {
    dirs.push_back(exe);
    dirs.push_back(exe + "/../lib/helisim");
  }
#ifdef HELISIM_MODULE_BUILD_DIR
  dirs.emplace_back(HELISIM_MODULE_BUILD_DIR);
#endif
  return dirs;
}

}  // namespace

void* ModuleSymbol(const std::string& name, const char* symbol, bool global) {
  static std::mutex mu;
  static std::map<std::string, void*> loaded;  // modules stay loaded for the process
  std::lock_guard<std::mutex> lock(mu);
  void*& handle = loaded[name];
  const std::string file = "libhelisim_" + name + ".so";
  std::string tried;
  if (!handle) {
    for (const std::string& dir : SearchDirs()) {
      const std::string path = dir + "/" + file;
      if (access(path.c_str(), R_OK) != 0) {
        tried += (tried.empty() ? "" : ", ") + path;
        continue;
      }
      handle = dlopen(path.c_str(), RTLD_NOW | (global ? RTLD_GLOBAL : RTLD_LOCAL));
      if (handle) break;
      const char* why = dlerror();
      tried += (tried.empty() ? "" : ", ") + path + " (" + (why ? why : "dlopen failed") + ")";
    }
    if (!handle) throw OutputError("cannot load the module " + file + "; looked in: " + tried);
  }
  dlerror();
  void* sym = dlsym(handle, symbol);
  if (!sym) throw OutputError("module " + file + " has no symbol " + symbol);
  return sym;
}

}  // namespace helisim::common
