// `setloc locate` for a person at a terminal: per stop the candidates and
// boxes, then the status, the pose with its guaranteed position box and its
// attitude, and the association in words (with many beacons, the matching).
// The JSON stays the contract; this text is for reading and may change.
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

// A candidate's matching of beacons to measurements. With three beacons and three measurements
// all matched (and for a candidate without a matching) as association_in_words says it; else
// "B0 = m2, B3 = m0, B5 = m1, B6 = m3; spurious m4; B1, B2, B4, B7 unseen": the matched beacons,
// the spurious measurements ("no spurious"), the unseen beacons, counted when more than
// kUnseenListed ("25 beacons unseen").
inline constexpr std::size_t kUnseenListed = 6;
std::string matching_in_words(const Candidate& c);
// Whether matching_in_words says it as association_in_words does.
bool described_by_association(const Candidate& c);

}  // namespace setloc::cli
