// The hand-off to a navigation filter: the guaranteed pose of a scene as a pose with a 6x6
// covariance (x, y, z, then a small rotation about the world X, Y, Z axes), printed in the
// order of a geometry_msgs/PoseWithCovariance, with the guaranteed box beside it.
#include <cmath>
#include <cstdio>
#include <random>

#include "setloc/locate/locate.hpp"
#include "setloc/simulation.hpp"

int main() {
  // A seeded synthetic recording with known truth: four stops one metre apart.
  setloc::SimulationOptions sim_options;
  sim_options.stops = 4;
  sim_options.sensor_in_vehicle.translation = {0.0, 0.0, 1.8};
  std::mt19937_64 rng(17);
  const setloc::SimulatedScene sim = setloc::simulate_scene(sim_options, &rng);

  setloc::LocateOptions options;
  // The scene gives bounds only; a theodolite's datasheet sigma would go here:
  // options.covariance.angle_sigma = setloc::AngleSigmaArcsec{30.0, 30.0};
  const setloc::LocateResult result = setloc::locate(sim.scene, options);
  const auto pose = result.pose_with_covariance();
  if (!pose) {
    std::printf("status %s: no unique pose to hand off\n", setloc::to_string(result.status));
    return 1;
  }
  const Eigen::Vector3d& t = pose->world_T_vehicle.translation();
  const auto q = pose->orientation_xyzw();
  std::printf("frame world (x forward, y left, z up), covariance from %s\n",
              setloc::to_string(pose->covariance.from));
  std::printf("position    %.4f %.4f %.4f\n", t.x(), t.y(), t.z());
  std::printf("orientation %.6f %.6f %.6f %.6f (x y z w)\n", q[0], q[1], q[2], q[3]);
  const auto& box = result.unique_candidate()->enclosure.position;
  const Eigen::Vector3d& truth = sim.world_T_vehicle[result.pose_stop].translation();
  const char* axis[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    std::printf("%s: error %+.4f m, sigma %.4f m, guaranteed [%.3f, %.3f]\n", axis[i],
                t[i] - truth[i], std::sqrt(pose->covariance.matrix(i, i)), box[i].lo(),
                box[i].hi());
  }
  std::printf("covariance (row-major, 36 numbers):\n");
  const auto c = pose->ros_covariance();
  for (int i = 0; i < 6; ++i) {
    for (int k = 0; k < 6; ++k) std::printf(" % .3e", c[6 * i + k]);
    std::printf("\n");
  }
  return 0;
}
