#include "jobs/job_types.hpp"

#include <array>
#include <chrono>
#include <cstdio>
#include <ctime>

namespace ballast::jobs {

namespace {
constexpr std::array<const char*, 5> kKinds = {"repose", "verification", "calibration", "loop", "lateral"};
constexpr std::array<const char*, 5> kStates = {"queued", "running", "succeeded", "failed", "cancelled"};

template <typename E, std::size_t N>
std::optional<E> lookup(const std::array<const char*, N>& names, const std::string& name) {
  for (std::size_t i = 0; i < N; ++i) {
    if (name == names[i]) return static_cast<E>(i);
  }
  return std::nullopt;
}
}  // namespace

const char* kind_name(JobKind kind) { return kKinds.at(static_cast<std::size_t>(kind)); }
std::optional<JobKind> parse_kind(const std::string& name) { return lookup<JobKind>(kKinds, name); }
const char* state_name(JobState state) { return kStates.at(static_cast<std::size_t>(state)); }
std::optional<JobState> parse_job_state(const std::string& name) { return lookup<JobState>(kStates, name); }
const char* state_name(RunState state) { return kStates.at(static_cast<std::size_t>(state)); }
std::optional<RunState> parse_run_state(const std::string& name) { return lookup<RunState>(kStates, name); }

bool is_final(JobState state) {
  return state == JobState::Succeeded || state == JobState::Failed || state == JobState::Cancelled;
}

std::string utc_now() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t seconds = std::chrono::system_clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char text[64];  // room for any int the format could print, which GCC checks
  std::snprintf(text, sizeof text, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1,
                tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms));
  return text;
}

}  // namespace ballast::jobs
