#pragma once
/// The statistics subcommands of `ballast` (designs, response-surface fits, optimisation, surfaces,
/// desirability, t tests, the laboratory repose statistics): the JSON and CSV edge of the stats library.
#include <string>
#include <vector>

#include "cli/commands.hpp"

namespace ballast::cli {

/// A data file or value the statistics refused (a CSV with a missing value, a bad FIT.json or lab file, a
/// model the runs cannot estimate, a factor outside its limits). It is a SceneInputError so that `ballast`
/// reports it the same way: the message alone, exit code 2.
class DataInputError : public SceneInputError {
 public:
  using SceneInputError::SceneInputError;
};

/// `ballast design bbd|ccd|factorial --factors A:LOW:HIGH,... [--center N] [--format csv|json] ...`.
int design_command(const std::vector<std::string>& args);

/// `ballast fit DATA.csv --response NAME [--factors ...] [--coding coded|actual] [--model TERMS | --select
/// backward ...] [--out FIT.json] [--table]`: the fit, ANOVA and diagnostics as JSON (FIT.json).
int fit_command(const std::vector<std::string>& args);

/// `ballast optimize FIT.json --target T [--tolerance D] [--fix A=V,...] [--check A=V,...]`.
int optimize_command(const std::vector<std::string>& args);

/// `ballast surface FIT.json --x B --y C [--at A=V] [--points N]`: predictions on a grid, as JSON.
int surface_command(const std::vector<std::string>& args);

/// `ballast desirability --goal FIT.json=KIND:LOW[:TARGET]:HIGH[:IMPORTANCE] ... [--fix A=V]`.
int desirability_command(const std::vector<std::string>& args);

/// `ballast ttest --sample X,... (--mu M | --against Y,... | --against-lab DATA.json) [--paired|--pooled]
/// [--margin D]`: t tests and the equivalence test for verification runs.
int ttest_command(const std::vector<std::string>& args);

/// `ballast lab repose DATA.json`: the seed paper's Eqs. (2)-(7) over laboratory repose tests.
int lab_command(const std::vector<std::string>& args);

}  // namespace ballast::cli
