// Subcommand registration. Each Register* adds one subcommand with its options and a
// callback that runs it; errors are thrown as maglev::InputError / maglev::SolverError.
#pragma once

namespace CLI {
class App;
}

namespace maglev::cli {

void RegisterSimulate(CLI::App& app);
void RegisterEquilibrium(CLI::App& app);
void RegisterRoots(CLI::App& app);
void RegisterDesign(CLI::App& app);
void RegisterInductance(CLI::App& app);
void RegisterFit(CLI::App& app);
void RegisterIdentify(CLI::App& app);
void RegisterValidate(CLI::App& app);
void RegisterReport(CLI::App& app);
void RegisterBatch(CLI::App& app);
void RegisterPlan(CLI::App& app);

}  // namespace maglev::cli
