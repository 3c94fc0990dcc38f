// Closed-form P3P, Lambda Twist (Persson & Nordberg, ECCV 2018): all λ > 0 with
// λ_i f_i = R X_i + t, from λ_i² + λ_j² − 2 λ_i λ_j cos θ_ij = d_ij² (Bouvet & Garcia 2001, eq. 4):
// a degenerate member of the pencil of two homogeneous conics (one real root of a cubic) splits
// into two planes, each holding at most two solution rays. Bearings f_i may point anywhere on the
// sphere. Preconditions: non-collinear world points, distinct bearings; otherwise no solution.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "setloc/eigen.hpp"
#include "setloc/se3.hpp"

namespace setloc {

struct P3PPose {
  Pose sensor_T_world;     // x_sensor = sensor_T_world * x_world
  Eigen::Vector3d lambda;  // λ_i f_i = x_sensor of world point i (a distance if |f_i| = 1)
};

// All solutions (at most 4), refined by Newton to the rounding level and accepted only if
// |λ_i² + λ_j² − 2 λ_i λ_j cos θ_ij − d_ij²| <= 1e-10 (λ_i² + λ_j² + d_ij²). Returns the count.
int p3p_distances(const std::array<Eigen::Vector3d, 3>& bearings,
                  const std::array<Eigen::Vector3d, 3>& world_points,
                  std::vector<Eigen::Vector3d>* lambdas);

int p3p(const std::array<Eigen::Vector3d, 3>& bearings,
        const std::array<Eigen::Vector3d, 3>& world_points, std::vector<P3PPose>* out);

// Indistinguishable beacons (Bouvet & Garcia 2001, eq. 11): world point k seen along
// bearings[association[k]]; pose.lambda[k] belongs to world point k.
struct P3PAssociatedPose {
  std::array<int, 3> association;
  P3PPose pose;
};

// The six associations in lexicographic order; equals, solution for solution, the union of
// p3p({bearings[m0], bearings[m1], bearings[m2]}, world_points) over the associations.
int p3p_all_associations(const std::array<Eigen::Vector3d, 3>& bearings,
                         const std::array<Eigen::Vector3d, 3>& world_points,
                         std::vector<P3PAssociatedPose>* out);

}  // namespace setloc
