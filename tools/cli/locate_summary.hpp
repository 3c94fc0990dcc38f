// `setloc locate` for a person at a terminal: per stop the candidates and
// boxes, then the status, the pose with its guaranteed position box and its
// attitude, and the association in words. The JSON stays the contract; this
// text is for reading and may change.
#pragma once

#include <string>

#include "setloc/locate/locate.hpp"

namespace setloc::cli {

std::string locate_summary(const LocateResult& result);

// "1 candidate", "2 candidates"; plural defaults to singular + "s".
std::string count_of(std::size_t n, const std::string& singular, const std::string& plural = "");

// "measurement 0 is beacon 2, measurement 1 is beacon 0, ..." for m_k = m[k],
// the index of the measurement of beacon k (indices from 0, as in the scene).
std::string association_in_words(const Association& m);

}  // namespace setloc::cli
