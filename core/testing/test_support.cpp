#include "cambench/testing/test_support.h"

#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>

#include "cambench/base/files.h"

namespace cambench::testing {

KeplerianElements random_leo(TestRandom& rng, double e_max) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  KeplerianElements el;
  el.a_m = rng.uniform(6.8e6, 8.0e6);
  el.e = rng.uniform(0.0, e_max);
  el.i_rad = rng.uniform(0.0, std::numbers::pi);
  el.raan_rad = rng.uniform(0.0, kTwoPi);
  el.argp_rad = rng.uniform(0.0, kTwoPi);
  el.mean_anomaly_rad = rng.uniform(0.0, kTwoPi);
  return el;
}

Vec3 textbook_j2_acceleration(const Vec3& r, double mu, double radius, double j2) {
  const double rn = r.norm();
  const double z2 = (r.z() / rn) * (r.z() / rn);
  const double k = -1.5 * j2 * mu * radius * radius / std::pow(rn, 5);
  Vec3 a = -mu / (rn * rn * rn) * r;
  a.x() += k * r.x() * (1.0 - 5.0 * z2);
  a.y() += k * r.y() * (1.0 - 5.0 * z2);
  a.z() += k * r.z() * (3.0 - 5.0 * z2);
  return a;
}

CartesianState rk4_j2(const CartesianState& start, double mu, double radius, double j2, double duration_s,
                      double step_s) {
  const long steps = std::lround(std::abs(duration_s) / step_s);
  const double h = duration_s / static_cast<double>(steps);
  Vec6 x = start.as_vector();
  // Kahan-compensated update keeps round-off from swamping the method's own error over many steps.
  Vec6 carry = Vec6::Zero();
  const auto f = [&](const Vec6& s) {
    // Fixed-size halves rather than the comma initializer, whose dynamic blocks GCC 12 takes for
    // 4-wide loads past a 3-vector's end under AVX2 (-Warray-bounds).
    Vec6 d;
    d.head<3>() = s.tail<3>();
    d.tail<3>() = textbook_j2_acceleration(s.head<3>(), mu, radius, j2);
    return d;
  };
  for (long i = 0; i < steps; ++i) {
    const Vec6 k1 = f(x);
    const Vec6 k2 = f(x + 0.5 * h * k1);
    const Vec6 k3 = f(x + 0.5 * h * k2);
    const Vec6 k4 = f(x + h * k3);
    const Vec6 increment = (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4) - carry;
    const Vec6 next = x + increment;
    carry = (next - x) - increment;
    x = next;
  }
  return CartesianState::from_vector(x);
}

CartesianState planted_debris(const CartesianState& protected_t0, double tc_s, double theta_rad,
                              double miss_m, double mu, double speed_ratio) {
  const CartesianState p = kepler_propagate(protected_t0, mu, tc_s);
  const Vec3 r_hat = p.position_m.normalized();
  const Vec3 v = speed_ratio * (Eigen::AngleAxisd(theta_rad, r_hat) * p.velocity_mps);
  return kepler_propagate({p.position_m + miss_m * r_hat, v}, mu, -tc_s);
}

namespace {

class ScratchFolder {
 public:
  ScratchFolder()
      : path_(std::filesystem::temp_directory_path() / ("cambench_test_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);  // a folder left by an earlier process with this pid
    std::filesystem::create_directories(path_);
    text_ = path_.string() + "/";
  }
  ~ScratchFolder() {
    if (std::getenv("CAMBENCH_KEEP_TEST_FILES") != nullptr) return;
    std::error_code ignored;  // a destructor at exit has no one to report to
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  const std::string& text() const { return text_; }

 private:
  std::filesystem::path path_;
  std::string text_;
};

}  // namespace

const std::string& scratch_folder() {
  static const ScratchFolder folder;
  return folder.text();
}

std::string read_file_bytes(const std::string& path) { return read_text_file(path).value_or(""); }

}  // namespace cambench::testing
