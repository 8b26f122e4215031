// maglev: identify magnetic-levitation rigs from lab data and design their controllers.
#include <CLI/CLI.hpp>
#include <iostream>
#include <utility>

#include "cli/commands.h"
#include "common/errors.h"
#include "identify/solver_log.h"

int main(int argc, char** argv) {
  maglev::identify::QuietSolverLog();
  CLI::App app{
      "maglev " MAGLEV_VERSION
      " — identify magnetic-levitation rigs from lab data and design their controllers.\n"
      "Rigs: Thomson's jumping ring (system = \"thomson_ring\"), the tuned-LC suspension\n"
      "(system = \"tuned_lc\") and the electromagnet-ball levitator (system = \"ball_levitator\").\n"
      "All quantities are SI. Exit status: 0 success; 1 the job ran but failed (solver, fit,\n"
      "design or regression); 2 bad usage or bad input; 3 internal error (a bug in maglev:\n"
      "please report it).",
      "maglev"};
  app.set_version_flag("--version", "maglev " MAGLEV_VERSION);
  app.require_subcommand(1);
  app.fallthrough(false);

  maglev::cli::RegisterSimulate(app);
  maglev::cli::RegisterEquilibrium(app);
  maglev::cli::RegisterRoots(app);
  maglev::cli::RegisterDesign(app);
  maglev::cli::RegisterInductance(app);
  maglev::cli::RegisterFit(app);
  maglev::cli::RegisterIdentify(app);
  maglev::cli::RegisterValidate(app);
  maglev::cli::RegisterReport(app);
  maglev::cli::RegisterBatch(app);
  maglev::cli::RegisterPlan(app);

  // CLI11 reports an unknown first word as "A subcommand is required": name it and list the
  // commands instead.
  std::string names;
  bool known = false;
  for (const CLI::App* sub : std::as_const(app).get_subcommands([](const CLI::App*) { return true; })) {
    names += (names.empty() ? "" : ", ") + sub->get_name();
    known = known || (argc >= 2 && sub->get_name() == argv[1]);
  }
  if (argc >= 2 && argv[1][0] != '-' && !known) {
    std::cerr << "maglev: error: unknown command '" << argv[1] << "'; the commands are: " << names
              << " (maglev --help)\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const maglev::InputError& e) {
    std::cerr << "maglev: error: " << e.what() << "\n";
    return 2;
  } catch (const maglev::SolverError& e) {
    std::cerr << "maglev: failed: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    // Neither bad input nor a failed job: a bug (e.g. std::logic_error from a broken
    // precondition), kept apart from status 1 so scripts do not mistake it for a failed fit.
    std::cerr << "maglev: internal error (a bug: please report it): " << e.what() << "\n";
    return 3;
  }
  return 0;
}
