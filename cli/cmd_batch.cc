// maglev batch plan: one independent job per rig, run and command of a fleet manifest
// (io/fleet_manifest.h), written as a job list for GNU parallel and, with --slurm, a Slurm
// job-array script. maglev schedules nothing itself: each job is one maglev command writing
// its own results file (docs/fleets.md).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <unistd.h>

#include "cli/commands.h"
#include "common/errors.h"
#include "io/fleet_manifest.h"
#include "io/output_set.h"

namespace maglev::cli {
namespace {

namespace fs = std::filesystem;

struct BatchPlanOptions {
  std::string manifest, jobs, slurm;
  std::string out;  // overrides the manifest's out (e.g. results outside a read-only dataset folder)
};

// A path as one shell word.
std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// This maglev binary, so that every job runs the version that planned it.
std::string SelfPath() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("maglev") : self.string();
}

void RunBatchPlan(const BatchPlanOptions& o) {
  FleetManifest m = ReadFleetManifest(o.manifest);
  if (!o.out.empty()) m.out = fs::absolute(o.out).lexically_normal().string();
  const std::string jobs = o.jobs.empty() ? m.out + "/jobs.txt" : o.jobs;
  if (o.jobs.empty()) fs::create_directories(m.out);  // the results' folder, where the list goes too
  std::vector<std::string> inputs = {o.manifest};
  for (const FleetRig& rig : m.rigs) inputs.push_back(rig.model);
  OutputSet outputs(inputs);
  outputs.Expect("--jobs", jobs);
  if (!o.slurm.empty()) outputs.Expect("--slurm", o.slurm);
  const std::string maglev = SelfPath();
  std::ostringstream list;
  size_t count = 0;
  for (const FleetRig& rig : m.rigs)
    for (const FleetRun& run : rig.runs)
      for (const FleetCommand& c : m.commands) {
        const std::string dir = m.out + "/" + rig.name + "/" + run.label;
        list << "mkdir -p " << Quote(dir) << " && " << Quote(maglev) << " " << c.name << " --model " << Quote(rig.model);
        for (const std::string& t : run.traces) list << " --trace " << Quote(t);
        if (!c.args.empty()) list << " " << c.args;
        list << " --json " << Quote(dir + "/" + c.name + ".json") << " > " << Quote(dir + "/" + c.name + ".log")
             << " 2>&1\n";
        ++count;
      }
  outputs.Add(jobs, list.str());
  if (!o.slurm.empty()) {
    std::ostringstream script;
    script << "#!/bin/bash\n# maglev batch plan " << o.manifest << ": one array task per line of " << jobs << "\n"
           << "#SBATCH --job-name=maglev\n#SBATCH --array=1-" << count << "\n#SBATCH --ntasks=1\n"
           << "#SBATCH --output=" << m.out << "/slurm-%A_%a.out\n"
           << "set -euo pipefail\nsed -n \"${SLURM_ARRAY_TASK_ID}p\" " << Quote(fs::absolute(jobs).string())
           << " | bash\n";
    outputs.Add(o.slurm, script.str());
  }
  outputs.Commit();
  std::cout << count << " jobs (" << m.rigs.size() << " rigs, " << m.commands.size() << " command(s)) written to "
            << jobs << "\nrun them with:   parallel --jobs $(nproc) --halt never < " << jobs << "\n";
  if (!o.slurm.empty()) std::cout << "or on Slurm:     sbatch " << o.slurm << "\n";
  std::cout << "then the fleet:  maglev report --fleet --results " << m.out << "/*/*/identify.json --out fleet.html\n";
}

}  // namespace

void RegisterBatch(CLI::App& app) {
  CLI::App* batch = app.add_subcommand("batch", "Plan many independent runs over a fleet of rigs (see `batch plan`)");
  batch->require_subcommand(1);
  auto o = std::make_shared<BatchPlanOptions>();
  CLI::App* plan = batch->add_subcommand(
      "plan",
      "Read a fleet manifest (TOML: out, [[rig]] name, model, [[rig.run]] label, traces = globs;\n"
      "[[command]] name = identify|validate, args) and write one independent job per rig, run and\n"
      "command: a job list for GNU parallel (one shell line per job) and, with --slurm, a Slurm\n"
      "job-array script. Each job writes <out>/<rig>/<run>/<command>.json and .log; nothing is\n"
      "shared while jobs run. `maglev report --fleet` reads the results (docs/fleets.md).");
  plan->add_option("manifest", o->manifest, "fleet manifest TOML")->required()->check(CLI::ExistingFile);
  plan->add_option("--jobs", o->jobs, "job list to write (default <out>/jobs.txt)");
  plan->add_option("--slurm", o->slurm, "also write a Slurm job-array script here");
  plan->add_option("--out", o->out, "results folder, instead of the manifest's out (relative to the working directory)");
  plan->callback([o] { RunBatchPlan(*o); });
}

}  // namespace maglev::cli
