// The whole 3-D capability as one library call: a scene and options in, a
// result out. Three beacons, one theodolite reading of them in unknown order,
// then a one-metre move and a second reading.
#include <cstdio>

#include "setloc/locate/locate.hpp"

int main() {
  setloc::Scene scene;
  scene.beacons = {Eigen::Vector3d(0.0, 0.0, 0.5), Eigen::Vector3d(32.0, 6.0, 2.5),
                   Eigen::Vector3d(9.0, 27.0, 1.2)};
  scene.range_min = 1.0;
  scene.range_max = 200.0;
  scene.azimuth_error_arcsec = 100.0;
  scene.elevation_error_arcsec = 100.0;
  scene.odometry_error = 0.01;
  scene.sensor_in_vehicle.translation = {0.0, 0.0, 1.8};
  // Azimuth and elevation (degrees) of the beacons, as the sensor reports them.
  setloc::Stop first;
  first.measurements = {{61.342185, -0.766689}, {92.865197, -3.282228}, {18.138488, 1.312905}};
  setloc::Stop second;
  second.odometry = 0.9985;
  second.measurements = {{62.438452, -0.789945}, {95.352752, -3.252174}, {18.718129, 1.376605}};
  scene.stops = {first, second};

  setloc::LocateOptions options;
  options.epsilon = 0.1;
  const setloc::LocateResult result = setloc::locate(scene, options);

  std::printf("status %s after %zu stop(s), %zu candidate(s) at stop 0\n",
              setloc::to_string(result.status), result.stops.size(),
              result.stops.front().candidates.size());
  const setloc::Candidate* unique = result.unique_candidate();
  if (!unique) return 1;
  const setloc::Pose& world_T_vehicle = *result.world_T_vehicle;
  const Eigen::Vector3d& t = world_T_vehicle.translation();
  std::printf("vehicle at (%.3f, %.3f, %.3f), yaw %.3f deg, association %d %d %d\n", t.x(), t.y(),
              t.z(), world_T_vehicle.rpy_deg().z(), unique->association[0], unique->association[1],
              unique->association[2]);
  return result.status == setloc::LocateStatus::kUnique ? 0 : 1;
}
