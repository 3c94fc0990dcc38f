// The solvers on arbitrary doubles: GGT, ToTal (single and batch, which must
// agree bit for bit), covariance, P3P (all six associations) and one set
// inversion with a small limit. No input may crash them, hang them, or make
// them return NaN with an "ok" status.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "setloc/error.hpp"
#include "setloc/locate/locate.hpp"
#include "setloc/p3p.hpp"
#include "setloc/planar/covariance.hpp"
#include "setloc/planar/ggt.hpp"
#include "setloc/planar/total.hpp"

namespace {

struct Reader {
  const std::uint8_t* data;
  std::size_t size;
  double next() {
    double v = 0.0;
    if (size >= sizeof v) {
      std::memcpy(&v, data, sizeof v);
      data += sizeof v;
      size -= sizeof v;
    }
    return v;
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Reader in{data, size};
  using namespace setloc;
  planar::Beacons b;
  for (auto& p : b) p = {in.next(), in.next()};
  const planar::Bearings z = {in.next(), in.next(), in.next()};
  for (const planar::Fix& f :
       {planar::ggt(b, z), planar::total(b, z), planar::ggt_reference(b, z)}) {
    if (f.status == planar::FixStatus::kOk &&
        !(std::isfinite(f.x) && std::isfinite(f.y) && std::isfinite(f.theta)))
      std::abort();
  }
  // The batch entry points on five triples made from z (four lanes and one
  // more): each fix must be the single solver's, bit for bit.
  const std::array<planar::Bearings, 5> zs = {{z,
                                               {z[1], z[2], z[0]},
                                               {z[1], z[0], z[2]},
                                               {-z[0], -z[1], -z[2]},
                                               {z[0] + 6.283185307179586, z[1], z[2] - 1e-9}}};
  std::array<planar::Fix, 5> batch;
  for (const bool ggt : {true, false}) {
    (ggt ? planar::ggt_batch : planar::total_batch)(b, zs, batch, {});
    for (std::size_t n = 0; n < zs.size(); ++n) {
      const planar::Fix f = ggt ? planar::ggt(b, zs[n]) : planar::total(b, zs[n]);
      const planar::Fix& g = batch[n];
      const auto same = [](double a, double c) { return std::memcmp(&a, &c, sizeof a) == 0; };
      if (f.status != g.status || !same(f.x, g.x) || !same(f.y, g.y) || !same(f.theta, g.theta) ||
          !same(f.reliability, g.reliability))
        std::abort();
    }
  }
  (void)planar::fix_covariance(b, in.next(), in.next(), 0.01);

  std::array<Eigen::Vector3d, 3> bearings, points;
  for (auto& v : bearings) v = {in.next(), in.next(), in.next()};
  for (auto& v : points) v = {in.next(), in.next(), in.next()};
  std::vector<P3PAssociatedPose> sols;
  p3p_all_associations(bearings, points, &sols);
  for (const auto& s : sols)
    if (!s.pose.lambda.allFinite()) std::abort();

  Scene scene;

  scene.beacons.resize(3);
  for (auto& v : scene.beacons) v = {in.next(), in.next(), in.next()};
  Stop stop;
  stop.measurements.resize(3);
  for (auto& m : stop.measurements) m = {in.next(), in.next()};
  scene.stops.push_back(stop);
  scene.range_max = 50.0;
  LocateOptions o;
  o.threads = 1;
  o.max_boxes = 64;
  o.deadline_seconds = 0.1;
  try {
    (void)locate(scene, o);
  } catch (const InvalidInput&) {
  }
  return 0;
}
