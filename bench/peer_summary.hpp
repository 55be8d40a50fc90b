#pragma once
// The comparison the peer benchmark prints: per code the mean and sd of the apex angle, the slope fit and
// H, Welch's t test between the codes and TOST (Schuirmann 1987) within a margin, and the per-core speed
// ratio; for the runs of one command, or per condition for the rows of a study's CSV (bench/peer-study).
#include <string>
#include <vector>

namespace ballast::bench {

/// One run of one code as the comparison needs it (a row of `ballast_bench_peer --csv`).
struct PeerRow {
  std::string condition;  ///< a study's condition; empty for the runs of one command
  std::string code;       ///< "ballast" or "liggghts"
  long seed = 0;
  bool measured = false;  ///< a heap was measured (the run did not fail, and there was a heap)
  double angle_deg = 0.0, slope_fit_deg = 0.0, apex_height = 0.0;  ///< deg, deg, m
  double sphere_steps_per_s = 0.0;
};

/// The equivalence margin on the angles (issue 16: the seeds' sd is 1.5-2 deg).
inline constexpr double kAngleMarginDeg = 1.5;

/// Prints the comparison of `rows` (one condition); `size_margin` (m, one mean particle size) is H's margin.
void print_peer_comparison(const std::vector<PeerRow>& rows, double size_margin);

/// Reads CSV rows written by --csv, with or without a leading `condition` column (bench/peer-study adds
/// one); a file without it makes one condition per lift speed and parameters. Throws std::runtime_error
/// naming the line of a bad row.
std::vector<PeerRow> read_peer_csv(const std::string& path);

/// Prints print_peer_comparison for each condition of `rows`, in the order they first appear.
void print_study_summary(const std::vector<PeerRow>& rows, double size_margin);

}  // namespace ballast::bench
