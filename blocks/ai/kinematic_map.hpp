// The extended differential drive kinematics of a skid-steer robot (eq. 3.1/4.2)
// and its pseudo-inverse (eq. 4.6 rows 2-3, eq. 5.15), as a matrix helper and a block.
#pragma once

#include <optional>
#include <string>

#include "engine/block.hpp"
#include "engine/params.hpp"
#include "engine/registry.hpp"

namespace aidrive {

enum class KinematicDirection {
  wheels_to_body,  ///< [w_L, w_R] -> [v_x, v_y, omega], eq. 4.2 (3x2)
  body_to_wheels,  ///< [v_x, v_y, omega] -> [w_L, w_R], pseudo-inverse, eq. 4.6 (2x3)
};

/// "wheels_to_body" / "body_to_wheels", or nothing.
std::optional<KinematicDirection> parse_kinematic_direction(const std::string& text);

/// The matrix of the mapping: wheels_to_body G = r alpha [1/2 1/2; 0 0; -1/b 1/b]
/// (eq. 4.3); body_to_wheels G^+ = 1/(r alpha) [1 0 -b/2; 1 0 b/2] (eq. 4.6, 5.15).
Eigen::MatrixXd kinematic_matrix(KinematicDirection direction, double r, double b, double alpha);

/// Reads the kinematic parameters `r`, `b`, `alpha` (default 1) of a block and
/// returns the matrix for `direction_param` (a string parameter naming the direction).
Eigen::MatrixXd kinematic_matrix_param(const Params& p, const std::string& direction_param);

/// in -> kinematic_matrix * in; stateless, continuous, direct feedthrough.
class KinematicMap : public Block {
 public:
  explicit KinematicMap(const Params& p);
  void output(const Context& c, std::span<Vector> y) override;
  const Eigen::MatrixXd& matrix() const { return G_; }

 private:
  Eigen::MatrixXd G_;
};

BlockDoc kinematic_map_doc();

}  // namespace aidrive
