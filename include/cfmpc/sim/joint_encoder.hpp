#pragma once
// The arm's joint position sensors as a robot reports them: each reading quantized to the sensor's
// resolution, with white noise on top. With `plant.sensing` a scenario's controller (and its
// offset-free estimate) sees these readings and a velocity differentiated from them
// (estimation/joint_velocity_filter.hpp), not the plant's exact state; a real arm gives no other.
//
// The DLR LWR's link-side joint position sensor measures the absolute angle to 0.01°, 1.745e-4 rad
// (DLR Institute of Robotics and Mechatronics, the LWR's joint sensors page, dlr.de/rm tabid-3978);
// its motor-side sensor, read through the gear, resolves finer. The resolution is a setting: 0 is an
// ideal encoder.
//
// Sized once; read() allocates nothing and throws nothing.

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <string>

namespace cfmpc {

struct JointEncoderSettings {
  double resolution = 0.0;  // [rad], the readings' step; 0: not quantized
  double noise = 0.0;       // σ [rad] of white noise added to each reading after quantization
  std::uint64_t seed = 1;   // the noise's sequence

  // Throws std::invalid_argument naming `where`, the field and the bad value (a resolution or noise
  // not finite and >= 0).
  void validate(const std::string& where) const;
};

class JointEncoder {
 public:
  // Throws std::invalid_argument on bad settings or nq < 1.
  JointEncoder(int nq, const JointEncoderSettings& settings);

  void reset();  // restarts the noise's sequence from the seed
  // The readings of the true angles q [rad] (nq); q of the wrong size or not finite reads as itself
  // (the plant reports that fault). No allocation, no throw.
  const Eigen::VectorXd& read(const Eigen::Ref<const Eigen::VectorXd>& q) noexcept;
  const Eigen::VectorXd& last() const { return reading_; }
  const JointEncoderSettings& settings() const { return settings_; }

 private:
  JointEncoderSettings settings_;
  std::mt19937_64 random_;
  std::normal_distribution<double> normal_;
  Eigen::VectorXd reading_;
};

}  // namespace cfmpc
