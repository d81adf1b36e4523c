// Helpers shared by the core tests: reproducible random orbits and independent reference solutions.
#pragma once

#include <cstdint>
#include <random>
#include <string>

#include "cambench/astro/kepler.h"
#include "cambench/base/types.h"

namespace cambench::testing {

// Uniform doubles from std::mt19937_64 (whose output the standard fixes), via our own transform.
class TestRandom {
 public:
  explicit TestRandom(std::uint64_t seed) : engine_(seed) {}
  double uniform(double lo, double hi) {
    const double u = static_cast<double>(engine_() >> 11) * 0x1.0p-53;
    return lo + (hi - lo) * u;
  }

 private:
  std::mt19937_64 engine_;
};

// A low Earth orbit: a in [6800, 8000] km, e <= e_max, any orientation.
KeplerianElements random_leo(TestRandom& rng, double e_max = 0.05);

// Textbook J2 acceleration, written independently of the force model's Legendre recursion.
Vec3 textbook_j2_acceleration(const Vec3& r, double mu, double radius, double j2);

// Classical fixed-step RK4 of the J2 problem (independent of CVODE), for a reference trajectory.
CartesianState rk4_j2(const CartesianState& start, double mu, double radius, double j2, double duration_s,
                      double step_s);

// A debris object that passes `miss_m` from the protected object at time tc under two-body motion: the
// protected velocity rotated by theta about the radial direction and scaled by `speed_ratio` (>= 1 keeps
// the perigee up; != 1 keeps the two periods apart, so the encounter does not repeat every orbit), the
// position offset radially (perpendicular to the relative velocity, so the offset is the miss distance).
// Returns its state at time 0.
CartesianState planted_debris(const CartesianState& protected_t0, double tc_s, double theta_rad,
                              double miss_m, double mu, double speed_ratio = 1.04);

// The whole content of a file ("" when it cannot be read: the comparison that follows fails).
std::string read_file_bytes(const std::string& path);

// A folder of this process's own for the files its tests write, ending in '/': cambench_test_<pid>
// under the system's temporary folder (ctest runs each test in a process of its own, several at once),
// created on the first call and removed with everything in it when the process exits, unless the
// environment sets CAMBENCH_KEEP_TEST_FILES (to look at them after a failure).
const std::string& scratch_folder();

}  // namespace cambench::testing
