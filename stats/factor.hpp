#pragma once
/// Factors of a designed experiment: a letter, a long name and unit, and the limits that coded -1 and +1
/// stand for; conversion between coded and actual units (Montgomery, Design and Analysis of Experiments, 8th
/// ed., Eq. 11.5: x_coded = (x - centre) / half_range).
#include <Eigen/Dense>
#include <string>
#include <vector>

namespace ballast::stats {

/// One factor. The letter (A, B, C, ...) names it in terms; `low` and `high` are in actual units.
struct Factor {
  std::string letter;  ///< "A" for the first factor, "B" for the second, ...
  std::string name;    ///< long name, such as "restitution"; the letter when none is given
  std::string unit;    ///< unit of the actual values, "" when dimensionless
  double low = -1.0;   ///< actual value at coded -1
  double high = 1.0;   ///< actual value at coded +1

  /// The actual value at coded 0.
  double centre() const { return 0.5 * (low + high); }
  /// Half the range: actual units per coded unit.
  double half_range() const { return 0.5 * (high - low); }
  /// Coded value of an actual one.
  double to_coded(double actual) const { return (actual - centre()) / half_range(); }
  /// Actual value of a coded one.
  double to_actual(double coded) const { return centre() + coded * half_range(); }
};

/// The units a model is fitted in: coded (-1 to +1 between the limits) or actual.
enum class Coding { Coded, Actual };

/// "coded" or "actual".
const char* coding_name(Coding coding);

/// The letter of the factor at `index`: 0 -> "A", 1 -> "B", ... (at most 26 factors).
std::string factor_letter(std::size_t index);

/// Factors with letters A, B, C, ... and the given limits and names (all of equal length, names may be
/// empty). Throws InputError if a limit is not finite or low >= high, naming the factor.
std::vector<Factor> make_factors(const std::vector<double>& low, const std::vector<double>& high,
                                 const std::vector<std::string>& names = {});

/// Checks that the factors are lettered A, B, C, ... in order and that low < high, both finite; throws
/// InputError naming the factor otherwise.
void validate_factors(const std::vector<Factor>& factors);

/// Actual values (rows: runs, columns: factors) in coded units.
Eigen::MatrixXd to_coded(const std::vector<Factor>& factors, const Eigen::MatrixXd& actual);

/// Coded values (rows: runs, columns: factors) in actual units.
Eigen::MatrixXd to_actual(const std::vector<Factor>& factors, const Eigen::MatrixXd& coded);

/// Actual values (rows: runs, columns: factors) in `coding`: coded, or unchanged.
Eigen::MatrixXd points_in(Coding coding, const std::vector<Factor>& factors, const Eigen::MatrixXd& actual);

/// Throws InputError if an actual setting lies outside its factor's limits (beyond a relative 1e-9 of the
/// range, to forgive round-off), naming the factor, the value and the limits. `what` starts the message.
void check_within_limits(const std::vector<Factor>& factors, const Eigen::VectorXd& actual,
                         const std::string& what);

}  // namespace ballast::stats
