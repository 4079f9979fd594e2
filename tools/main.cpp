// helisim: the command line. Only here are exceptions turned into exit codes:
//   0 success (a simulated crash is a result, not an error), 1 internal failure,
//   2 bad input (scenario, log, model, options), 3 cannot write outputs, 130 interrupted.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "common/errors.h"
#include "fdi/errors.h"
#include "sim/errors.h"
#include "tools/commands.h"
#include "tools/plot.h"

int main(int argc, char** argv) {
  CLI::App app{"helisim " HELISIM_VERSION
               ": closed-loop nonlinear helicopter simulation with sensor faults, and OKID-based fault detection"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "helisim " HELISIM_VERSION);
  int exit_code = 0;
  helisim::tools::RegisterRun(app, exit_code);
  helisim::tools::RegisterCheck(app, exit_code);
  helisim::tools::RegisterIdentify(app, exit_code);
  helisim::tools::RegisterValidate(app, exit_code);
  helisim::tools::RegisterFdi(app, exit_code);
  helisim::tools::RegisterCalibrate(app, exit_code);
  helisim::tools::RegisterImport(app, exit_code);
  helisim::tools::RegisterCampaign(app, exit_code);
  helisim::tools::RegisterBaseline(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  } catch (const helisim::common::InputError& e) {  // every reader's bad input (scenario, model, log, ...)
    std::fprintf(stderr, "helisim: error: %s\n", e.what());
    return 2;
  } catch (const helisim::sim::UsageError& e) {
    std::fprintf(stderr, "helisim: error: %s\n", e.what());
    return 2;
  } catch (const helisim::fdi::IdentificationError& e) {
    std::fprintf(stderr, "helisim: cannot identify or design from these data: %s\n", e.what());
    return 2;
  } catch (const helisim::sim::SetupError& e) {
    std::fprintf(stderr, "helisim: cannot set up the run: %s\n", e.what());
    return 2;
  } catch (const helisim::common::OutputError& e) {
    std::fprintf(stderr, "helisim: cannot write output: %s\n", e.what());
    return 3;
  } catch (const helisim::plot::PlotError& e) {
    std::fprintf(stderr, "helisim: cannot write a plot: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "helisim: internal error: %s\n", e.what());
    return 1;
  }
  return exit_code;
}
