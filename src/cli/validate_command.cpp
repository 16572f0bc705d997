// binsynth validate DATASET: checks a BOP dataset and lists its problems.
#include <iostream>

#include "cli/commands.h"
#include "core/error.h"
#include "dataset/bop_validator.h"

namespace binsynth {

Command addValidateCommand(CLI::App& app, const GlobalOptions&) {
  auto dir = std::make_shared<std::string>();
  auto maxProblems = std::make_shared<size_t>(50);
  CLI::App* sub = app.add_subcommand("validate", "Check a BOP dataset: files, keys, poses, masks and geometry");
  sub->add_option("dataset", *dir, "Dataset root (holds models/ and the split folders)")->required();
  sub->add_option("--max-problems", *maxProblems, "Stop listing after this many problems");
  auto run = [dir, maxProblems]() -> int {
    if (!std::filesystem::is_directory(*dir)) throw InputError(*dir + ": not a folder");
    const ValidationReport r = validateBopDataset(*dir, *maxProblems);
    for (const auto& p : r.problems) std::cout << "problem: " << p << "\n";
    std::cout << r.scenes << " scenes, " << r.images << " images, " << r.instances << " instances: "
              << (r.ok() ? "valid" : std::to_string(r.problems.size()) + " problem(s)") << "\n";
    return r.ok() ? 0 : 1;
  };
  return {sub, run};
}

}  // namespace binsynth
