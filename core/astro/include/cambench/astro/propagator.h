// Numerical propagation of N objects with SUNDIALS CVODE (Adams), design §5.
//
// All objects share one CVODE state vector (6 per object, plus 36 per object for the optional
// state-transition matrix), so one integrator serves an episode and closest approaches between the
// primary object and each other object are roots of continuous switching functions
// g_k(t) = (r_k - r_p) . (v_k - v_p), found by CVODE's root finder where g_k crosses zero upwards.
#pragma once

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "cambench/astro/force_model.h"
#include "cambench/base/error.h"
#include "cambench/base/types.h"

namespace cambench {

// Defaults were chosen by measurement (bench/micro, docs/propagation.md): CVODE's Adams method at
// rtol 1e-10 drifts 5-300 m along-track over one LEO day, while rtol 1e-12 with a tighter corrector
// (convergence coefficient 0.01) stays below 0.1 m in about the same number of steps.
struct PropagatorOptions {
  enum class Iteration { kFixedPoint, kNewton };

  double rtol = 1e-12;
  double atol_position_m = 1e-8;
  double atol_velocity_mps = 1e-11;
  double atol_stm = 1e-8;                           // absolute tolerance on state-transition-matrix entries
  Iteration iteration = Iteration::kFixedPoint;     // the orbit problem is not stiff: no Jacobian needed
  double nonlinear_convergence_coefficient = 0.01;  // CVODE's default 0.1 leaves corrector noise
  int max_nonlinear_iterations = 5;
  int max_order = 12;  // Adams order limit (1..12)
  long max_steps_per_call = 1'000'000;
  bool compute_stm = false;  // integrate the 6x6 variational equations of every object
  // CVODE's vector kernels: the short-vector ones (same arithmetic, less dispatch) or, as a baseline
  // for benchmarks, NVECTOR_SERIAL's own.
  bool short_vector_kernels = true;
  // The norm of CVODE's local error test. kWholeState is SUNDIALS' weighted RMS over the whole state, in
  // which one object's error is diluted by the others'; kWorstObject takes the worst object's own RMS
  // (and, with the STM, the worst column's), so a step passes only if every object's own test would,
  // and each object of a shared state keeps about its accuracy alone (the generator's batches,
  // docs/propagation.md).
  enum class ErrorNorm { kWholeState, kWorstObject };
  ErrorNorm error_norm = ErrorNorm::kWholeState;
  // Reaching the Earth's surface ends the propagation with a PropagationError. Off for dynamics that
  // treat the Earth as a point (Space Navigator's scenarios have debris with perigees inside it).
  bool detect_surface_impact = true;
  // How the objects move. kAutomatic: in closed form where the force model is a point mass and no
  // state-transition matrix is asked for (every object on its KeplerOrbit: exact to round-off, and
  // cheaper than CVODE; docs/propagation.md), by CVODE otherwise. kNumerical: always CVODE (to measure
  // it against the closed form). The tolerances above apply to CVODE only.
  enum class Method { kAutomatic, kNumerical };
  Method method = Method::kAutomatic;

  // Options with this rtol and absolute tolerances scaled with it as in the defaults
  // (rtol x 1e4 m, rtol x 10 m/s).
  static PropagatorOptions for_rtol(double rtol);

  bool IsValid(std::string* error) const;
};

// Whether a Propagator with these options moves its objects in closed form (PropagatorOptions::Method):
// a point-mass force model without drag, Method::kAutomatic and no STM asked for. (Objects on open
// orbits are then still integrated by CVODE.)
bool moves_in_closed_form(const ForceModel& model, const PropagatorOptions& options);

// A local minimum of the distance between the primary object and another object.
struct ClosestApproach {
  int object = -1;  // index of the other object
  double tca_s = 0.0;
  double miss_m = 0.0;
  double relative_speed_mps = 0.0;
  CartesianState primary;  // states at TCA
  CartesianState secondary;
};

struct PropagatorStats {
  bool analytic = false;  // moved in closed form: steps are samples, rhs_evaluations orbit evaluations
  long steps = 0;
  long rhs_evaluations = 0;
  long root_evaluations = 0;
  long reinits = 0;
};

// Thrown when integration fails or an object falls below the Earth's surface.
class PropagationError : public Error {
 public:
  using Error::Error;
};

class Propagator {
 public:
  // Throws std::invalid_argument for invalid options, non-finite states or fewer than one object.
  Propagator(ForceModel model, double t0_s, std::vector<CartesianState> states,
             PropagatorOptions options = {}, std::vector<DragProperties> drag = {});
  ~Propagator();
  Propagator(Propagator&&) noexcept;
  Propagator& operator=(Propagator&&) noexcept;
  Propagator(const Propagator&) = delete;
  Propagator& operator=(const Propagator&) = delete;

  double time_s() const;
  int object_count() const;
  const CartesianState& state(int object) const;
  const std::vector<CartesianState>& states() const;
  const ForceModel& force_model() const;
  const PropagatorOptions& options() const;
  PropagatorStats stats() const;
  bool analytic() const;  // moving in closed form (PropagatorOptions::Method)

  // Report closest approaches between `primary` and every other object from now on. The primary is
  // one of the integrated objects.
  void watch_closest_approaches(int primary);

  // An object that moves by an ephemeris instead of the force model (debris moved by SGP4, design
  // §5): its state at any time of the propagation is state_at(t_s), which may throw to say it has
  // none (the propagation then fails with a PropagationError carrying that message). It takes the
  // next object index; it does not burn, has no STM and no surface check of its own, and its closest
  // approaches with the primary are the same upward roots of dr.dv. CVODE only: refused
  // (std::logic_error) while the objects move in closed form (PropagatorOptions::Method::kNumerical).
  using Ephemeris = std::function<CartesianState(double t_s)>;
  void add_ephemeris_object(Ephemeris state_at);

  // How propagate_to reaches its epoch. kExact: CVODE's stop time makes the last step end exactly there
  // (the state is a step's own result: use it before a burn). kInterpolated: CVODE steps past it and the
  // state is its dense-output interpolant (same order of accuracy; the shortened step and its regrowth
  // are saved, about 20 % of an episode with 100 stops, bench/micro).
  enum class Landing { kExact, kInterpolated };

  // Integrates to t_s (forwards or backwards) and returns the closest approaches passed on the way, in
  // time order.
  std::vector<ClosestApproach> propagate_to(double t_s, Landing landing = Landing::kExact);

  // Visits the states at each grid time (monotone, in one direction), interpolated from CVODE's own
  // dense output so that the grid does not shorten the steps; ends exactly at grid.back().
  using SampleVisitor = std::function<void(double t_s, const std::vector<CartesianState>& states)>;
  std::vector<ClosestApproach> sample(std::span<const double> grid_s, const SampleVisitor& visit);

  // Impulsive burn now: adds dv (inertial, m/s) to the object's velocity and restarts the integrator
  // at this exact epoch. The state-transition matrix is kept (a burn does not change the dynamics).
  void apply_burn(int object, const Vec3& dv_inertial_mps);

  // d state(t) / d state(t_ref) of one object, where t_ref is t0 or the last reset_stm().
  // Throws std::logic_error unless options().compute_stm.
  Mat6 stm(int object) const;
  void reset_stm();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Closest approaches of `primary` with every other object over [t0, t_end_s + end_margin_s] with miss
// distance below `screening_distance_m` (design §5: a minimum just past the window's end is not lost).
struct ConjunctionScreening {
  double screening_distance_m = 2000.0;
  double end_margin_s = 600.0;
};
std::vector<ClosestApproach> find_conjunctions(const ForceModel& model, double t0_s,
                                               const std::vector<CartesianState>& states, double t_end_s,
                                               int primary = 0, const ConjunctionScreening& screening = {},
                                               const PropagatorOptions& options = {});

}  // namespace cambench
