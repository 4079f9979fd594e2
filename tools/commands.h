#pragma once
/// \file
/// Sub-commands of the `helisim` command line. Each Register* adds one CLI11 sub-command whose
/// callback runs it and stores its exit code in `exit_code`. Library errors propagate as typed
/// exceptions; main() maps them to exit codes (2 for bad input).

#include <CLI/CLI.hpp>

namespace helisim::tools {

void RegisterRun(CLI::App& app, int& exit_code);        // cmd_run.cpp
void RegisterCheck(CLI::App& app, int& exit_code);      // cmd_run.cpp
void RegisterIdentify(CLI::App& app, int& exit_code);   // cmd_identify.cpp
void RegisterValidate(CLI::App& app, int& exit_code);   // cmd_identify.cpp
void RegisterImport(CLI::App& app, int& exit_code);     // cmd_import.cpp
void RegisterFdi(CLI::App& app, int& exit_code);        // cmd_fdi.cpp
void RegisterCalibrate(CLI::App& app, int& exit_code);  // cmd_fdi.cpp
void RegisterCampaign(CLI::App& app, int& exit_code);   // cmd_campaign.cpp
void RegisterBaseline(CLI::App& app, int& exit_code);   // cmd_baseline.cpp

}  // namespace helisim::tools
