#pragma once
/// The one error type of the statistics library: input it cannot work with.
#include <stdexcept>

namespace ballast::stats {

/// Input the statistics cannot work with (a missing value, a model with more terms than runs, a factor
/// outside its limits); the message names the field and the reason.
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace ballast::stats
