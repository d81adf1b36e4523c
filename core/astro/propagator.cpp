#include "cambench/astro/propagator.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include <sunnonlinsol/sunnonlinsol_newton.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "cambench/base/format.h"
#include "force_model_eval.h"
#include "short_vector_kernels.h"
#include "sundials_compat.h"
#include "two_body_motion.h"

namespace cambench {
namespace {

// RAII owners of every SUNDIALS object; Impl declares them so that they are freed integrator first,
// then solvers, vectors and the context, as SUNDIALS asks.
struct ContextDeleter {
  void operator()(SUNContext ctx) const { SUNContext_Free(&ctx); }
};
struct VectorDeleter {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct CvodeDeleter {
  void operator()(void* mem) const { CVodeFree(&mem); }
};
struct NonlinearSolverDeleter {
  void operator()(SUNNonlinearSolver s) const { SUNNonlinSolFree(s); }
};
struct LinearSolverDeleter {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
};
using ContextPtr = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter>;
using VectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter>;
using CvodePtr = std::unique_ptr<void, CvodeDeleter>;
using NonlinearSolverPtr = std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, NonlinearSolverDeleter>;
using LinearSolverPtr = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverDeleter>;
using MatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;

// std::ptrdiff_t, so that offsets like kStateSize * k are computed in pointer width.
constexpr std::ptrdiff_t kStateSize = 6;
constexpr std::ptrdiff_t kStmSize = 36;

}  // namespace

bool moves_in_closed_form(const ForceModel& model, const PropagatorOptions& options) {
  return options.method == PropagatorOptions::Method::kAutomatic && model.zonal_degree() == 0 &&
         !model.has_drag() && !options.compute_stm;
}

PropagatorOptions PropagatorOptions::for_rtol(double rtol) {
  PropagatorOptions o;
  o.rtol = rtol;
  o.atol_position_m = rtol * 1e4;
  o.atol_velocity_mps = rtol * 10.0;
  return o;
}

bool PropagatorOptions::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  // Below about 1e-15 CVODE refuses every step (CV_TOO_MUCH_ACC: beyond double precision).
  if (!(rtol >= 1e-15 && rtol < 1e-2))
    return fail("rtol must be in [1e-15, 1e-2), got " + format_double(rtol));
  if (!(atol_position_m > 0.0) || !std::isfinite(atol_position_m))
    return fail("atol_position_m must be positive");
  if (!(atol_velocity_mps > 0.0) || !std::isfinite(atol_velocity_mps)) {
    return fail("atol_velocity_mps must be positive");
  }
  if (!(atol_stm > 0.0) || !std::isfinite(atol_stm)) return fail("atol_stm must be positive");
  if (!(nonlinear_convergence_coefficient > 0.0 && nonlinear_convergence_coefficient <= 1.0)) {
    return fail("nonlinear_convergence_coefficient must be in (0, 1]");
  }
  if (max_nonlinear_iterations < 1) return fail("max_nonlinear_iterations must be positive");
  if (max_order < 1 || max_order > 12) return fail("max_order must be in 1..12 for the Adams method");
  if (max_steps_per_call < 1) return fail("max_steps_per_call must be positive");
  return true;
}

struct Propagator::Impl {
  Impl(ForceModel m, PropagatorOptions o) : model(std::move(m)), options(o) {}

  ForceModel model;
  PropagatorOptions options;
  std::vector<DragProperties> drag;
  int n = 0;  // integrated objects; those of `ephemerides` follow them
  std::vector<Ephemeris> ephemerides;
  std::string ephemeris_error;  // why an ephemeris had no state, for the exception
  int primary = -1;             // watched object, -1 when not watching
  double t = 0.0;               // current epoch (the integrator sits exactly here unless sampling)
  int direction = 0;            // +1 / -1 once integrating, 0 right after (re)initialisation
  std::vector<CartesianState> states;
  long reinits = 0;
  std::string last_error;

  ContextPtr ctx;
  VectorPtr y;
  VectorPtr abstol;
  NonlinearSolverPtr nls;
  MatrixPtr matrix;
  LinearSolverPtr linear_solver;
  CvodePtr cvode;  // declared last, so destroyed first: CVodeFree before the solvers it points to
  std::unique_ptr<detail::TwoBodyMotion> motion;  // in closed form instead of CVODE

  sunindextype size() const { return n * (kStateSize + (options.compute_stm ? kStmSize : 0)); }
  double* data() const { return N_VGetArrayPointer(y.get()); }

  // `at`: where the failure happened when it is not the current epoch (an integration that failed
  // after reaching t_reached from t).
  void check(int flag, const char* what, std::optional<double> at = std::nullopt) const {
    if (flag < 0) {
      std::ostringstream msg;
      // SUNDIALS allocates the name with malloc and leaves it to the caller to free.
      const std::unique_ptr<char, decltype(&std::free)> name(CVodeGetReturnFlagName(flag), &std::free);
      msg << "CVODE " << what << " failed (" << (name ? name.get() : "unknown flag") << ")";
      if (!ephemeris_error.empty()) {
        msg << ": " << ephemeris_error;
      } else if (!last_error.empty()) {
        msg << ": " << last_error;
      }
      msg << " at t = " << format_double(at.value_or(t)) << " s";
      if (at && *at != t) msg << " (integrating from t = " << format_double(t) << " s)";
      throw PropagationError(msg.str());
    }
  }

  void load_states() {
    const double* y_data = data();
    for (int k = 0; k < n; ++k) {
      states[k].position_m = Eigen::Map<const Vec3>(y_data + kStateSize * k);
      states[k].velocity_mps = Eigen::Map<const Vec3>(y_data + kStateSize * k + 3);
    }
    refresh_ephemerides();
  }

  int total() const { return n + static_cast<int>(ephemerides.size()); }

  // The ephemeris objects' states at the current epoch.
  void refresh_ephemerides() {
    for (std::size_t j = 0; j < ephemerides.size(); ++j)
      states[static_cast<std::size_t>(n) + j] = ephemeris_at(j, t);
  }

  CartesianState ephemeris_at(std::size_t j, double at) const {
    try {
      return ephemerides[j](at);
    } catch (const std::exception& e) {
      throw PropagationError("object " + std::to_string(n + static_cast<int>(j)) +
                             " (ephemeris) at t = " + format_double(at) + " s: " + e.what());
    }
  }

  static int rhs(sunrealtype /*t*/, N_Vector y, N_Vector ydot, void* user_data) {
    const Impl& self = *static_cast<const Impl*>(user_data);
    const double* x = N_VGetArrayPointer(y);
    double* dx = N_VGetArrayPointer(ydot);
    const int n = self.n;
    for (int k = 0; k < n; ++k) {
      const Eigen::Map<const Vec3> r(x + kStateSize * k), v(x + kStateSize * k + 3);
      const double r2 = r.squaredNorm();
      if (!(r2 > 1.0) || !std::isfinite(r2)) return -1;  // at the centre or non-finite: unrecoverable
      Eigen::Map<Vec3>(dx + kStateSize * k) = v;
      if (!self.options.compute_stm) {
        Eigen::Map<Vec3>(dx + kStateSize * k + 3) =
            detail::total_acceleration<double>(self.model, self.drag[k], Vec3(r), Vec3(v));
        continue;
      }
      Vec3 a;
      Mat3 da_dr, da_dv;
      self.model.acceleration_jacobian(r, v, self.drag[k], &a, &da_dr, &da_dv);
      Eigen::Map<Vec3>(dx + kStateSize * k + 3) = a;
      // Phi' = A Phi with A = [[0, I], [da/dr, da/dv]].
      const Eigen::Map<const Mat6> phi(x + kStateSize * n + kStmSize * k);
      Eigen::Map<Mat6> dphi(dx + kStateSize * n + kStmSize * k);
      dphi.topRows<3>() = phi.bottomRows<3>();
      dphi.bottomRows<3>() = da_dr * phi.topRows<3>() + da_dv * phi.bottomRows<3>();
    }
    return 0;
  }

  // Switching functions: first |r_k|^2 - R^2 for every object (surface impact, crossing downwards),
  // then, when watching, g_k = (r_k - r_p) . (v_k - v_p) for each k != primary (closest approach,
  // crossing upwards), in object order.
  static int roots(sunrealtype t, N_Vector y, sunrealtype* gout, void* user_data) {
    Impl& self = *static_cast<Impl*>(user_data);
    const double* x = N_VGetArrayPointer(y);
    const double surface2 = self.model.constants().radius_m * self.model.constants().radius_m;
    const int impacts = self.impact_root_count();
    for (int k = 0; k < impacts; ++k)
      gout[k] = Eigen::Map<const Vec3>(x + kStateSize * k).squaredNorm() - surface2;
    if (self.primary < 0) return 0;
    const Eigen::Map<const Vec3> rp(x + kStateSize * self.primary), vp(x + kStateSize * self.primary + 3);
    int out = impacts;
    for (int k = 0; k < self.n; ++k) {
      if (k == self.primary) continue;
      const Eigen::Map<const Vec3> r(x + kStateSize * k), v(x + kStateSize * k + 3);
      gout[out++] = (r - rp).dot(v - vp);
    }
    // Ephemeris objects: their states at this time. A failure cannot cross CVODE's C code as an
    // exception: it is kept for the error CVODE's failure turns into.
    for (std::size_t j = 0; j < self.ephemerides.size(); ++j) {
      try {
        const CartesianState e = self.ephemeris_at(j, t);
        gout[out++] = (e.position_m - rp).dot(e.velocity_mps - vp);
      } catch (const std::exception& e) {
        self.ephemeris_error = e.what();
        return -1;
      }
    }
    return 0;
  }

  // CVODE's messages are kept for the exception that reports the failure, not printed.
#if SUNDIALS_VERSION_MAJOR >= 7
  static void error_handler(int /*line*/, const char* function, const char* /*file*/, const char* msg,
                            SUNErrCode /*code*/, void* data, SUNContext /*ctx*/) {
    static_cast<Impl*>(data)->last_error = std::string(function) + ": " + msg;
  }
#else
  static void error_handler(int /*code*/, const char* /*module*/, const char* function, char* msg,
                            void* data) {
    static_cast<Impl*>(data)->last_error = std::string(function) + ": " + msg;
  }
#endif

  void create() {
    SUNContext raw_ctx = nullptr;
    if (detail::create_sundials_context(&raw_ctx) != 0) throw PropagationError("SUNContext_Create failed");
    ctx.reset(raw_ctx);
#if SUNDIALS_VERSION_MAJOR >= 7
    // Ours instead of the default handler, which prints to stderr.
    if (SUNContext_ClearErrHandlers(raw_ctx) != 0 ||
        SUNContext_PushErrHandler(raw_ctx, &Impl::error_handler, this) != 0)
      throw PropagationError("SUNContext_PushErrHandler failed");
#endif
    y.reset(N_VNew_Serial(size(), ctx.get()));
    abstol.reset(N_VNew_Serial(size(), ctx.get()));
    if (!y || !abstol) throw PropagationError("cannot allocate CVODE vectors");
    // CVODE clones its work vectors from y, so they all inherit the short-vector kernels.
    if (options.short_vector_kernels) detail::use_short_vector_kernels(y.get());
    if (options.error_norm == PropagatorOptions::ErrorNorm::kWorstObject)
      detail::use_worst_block_norm(y.get());
    double* tol = N_VGetArrayPointer(abstol.get());
    for (int k = 0; k < n; ++k) {
      for (int j = 0; j < 3; ++j) {
        tol[kStateSize * k + j] = options.atol_position_m;
        tol[kStateSize * k + 3 + j] = options.atol_velocity_mps;
      }
    }
    if (options.compute_stm) {
      std::fill(tol + kStateSize * n, tol + size(), options.atol_stm);
    }
    write_states_to_y();
    if (options.compute_stm) set_stm_identity();

    cvode.reset(CVodeCreate(CV_ADAMS, ctx.get()));
    if (!cvode) throw PropagationError("CVodeCreate failed");
    void* mem = cvode.get();
#if SUNDIALS_VERSION_MAJOR < 7
    check(CVodeSetErrHandlerFn(mem, &Impl::error_handler, this), "SetErrHandlerFn");
#endif
    check(CVodeInit(mem, &Impl::rhs, t, y.get()), "Init");
    check(CVodeSetUserData(mem, this), "SetUserData");
    check(CVodeSVtolerances(mem, options.rtol, abstol.get()), "SVtolerances");
    check(CVodeSetMaxOrd(mem, options.max_order), "SetMaxOrd");
    check(CVodeSetMaxNumSteps(mem, options.max_steps_per_call), "SetMaxNumSteps");
    check(CVodeSetNonlinConvCoef(mem, options.nonlinear_convergence_coefficient), "SetNonlinConvCoef");
    arm_roots();
    if (options.iteration == PropagatorOptions::Iteration::kFixedPoint) {
      nls.reset(SUNNonlinSol_FixedPoint(y.get(), 0, ctx.get()));
      if (!nls) throw PropagationError("SUNNonlinSol_FixedPoint failed");
      check(CVodeSetNonlinearSolver(mem, nls.get()), "SetNonlinearSolver");
      check(CVodeSetMaxNonlinIters(mem, options.max_nonlinear_iterations), "SetMaxNonlinIters");
    } else {
      // Newton with a dense, finite-difference Jacobian (CVODE's default difference quotient).
      nls.reset(SUNNonlinSol_Newton(y.get(), ctx.get()));
      matrix.reset(SUNDenseMatrix(size(), size(), ctx.get()));
      linear_solver.reset(SUNLinSol_Dense(y.get(), matrix.get(), ctx.get()));
      if (!nls || !matrix || !linear_solver) throw PropagationError("cannot create the Newton solver");
      check(CVodeSetNonlinearSolver(mem, nls.get()), "SetNonlinearSolver");
      check(CVodeSetLinearSolver(mem, linear_solver.get(), matrix.get()), "SetLinearSolver");
      check(CVodeSetMaxNonlinIters(mem, options.max_nonlinear_iterations), "SetMaxNonlinIters");
    }
  }

  void write_states_to_y() {
    double* y_data = data();
    for (int k = 0; k < n; ++k) {
      Eigen::Map<Vec3>(y_data + kStateSize * k) = states[k].position_m;
      Eigen::Map<Vec3>(y_data + kStateSize * k + 3) = states[k].velocity_mps;
    }
  }

  void set_stm_identity() {
    double* y_data = data();
    for (int k = 0; k < n; ++k) Eigen::Map<Mat6>(y_data + kStateSize * n + kStmSize * k).setIdentity();
  }

  // Restart at the current epoch from y (after a burn, an STM reset or a change of direction).
  void reinit() {
    check(CVodeReInit(cvode.get(), t, y.get()), "ReInit");
    direction = 0;
    ++reinits;
  }

  int impact_root_count() const { return options.detect_surface_impact ? n : 0; }
  int root_count() const { return impact_root_count() + (primary >= 0 ? total() - 1 : 0); }

  void arm_roots() {
    const int count = root_count();
    check(CVodeRootInit(cvode.get(), count, count > 0 ? &Impl::roots : nullptr), "RootInit");
    if (count == 0) return;
    std::vector<int> direction_of(static_cast<std::size_t>(count), 1);  // minima of distance
    std::fill(direction_of.begin(), direction_of.begin() + impact_root_count(),
              -1);  // going below the surface
    check(CVodeSetRootDirection(cvode.get(), direction_of.data()), "SetRootDirection");
    check(CVodeSetNoInactiveRootWarn(cvode.get()), "SetNoInactiveRootWarn");
  }

  // With `at_surface`, that object has just reached the surface (an impact root): report it even
  // though round-off may leave it a hair above.
  void check_above_surface(int at_surface = -1) const {
    if (!options.detect_surface_impact) return;
    const double surface = model.constants().radius_m;
    for (int k = 0; k < n; ++k) {
      const double r = states[k].position_m.norm();
      if (!(r > surface) || k == at_surface) {
        std::ostringstream msg;
        msg << "object " << k << " fell below the Earth's surface (radius " << format_double(surface)
            << " m; r = " << format_double(r) << " m) at t = " << format_double(t) << " s";
        throw PropagationError(msg.str());
      }
    }
  }

  // Handles the roots CVODE just returned at t_root (y holds the state there): an impact is an error,
  // a closest approach is recorded.
  void record_roots(double t_root, std::vector<ClosestApproach>* events) {
    std::vector<int> found(static_cast<std::size_t>(root_count()), 0);
    check(CVodeGetRootInfo(cvode.get(), found.data()), "GetRootInfo");
    for (int k = 0; k < impact_root_count(); ++k) {
      if (found[static_cast<std::size_t>(k)] != 0) {
        t = t_root;
        load_states();
        check_above_surface(k);
      }
    }
    if (primary < 0 || events == nullptr) return;
    const double* x = data();
    const Eigen::Map<const Vec3> rp(x + kStateSize * primary), vp(x + kStateSize * primary + 3);
    int slot = impact_root_count();
    for (int k = 0; k < n; ++k) {
      if (k == primary) continue;
      if (found[static_cast<std::size_t>(slot++)] > 0) {
        ClosestApproach ca;
        ca.object = k;
        ca.tca_s = t_root;
        ca.primary = {rp, vp};
        ca.secondary = {Eigen::Map<const Vec3>(x + kStateSize * k),
                        Eigen::Map<const Vec3>(x + kStateSize * k + 3)};
        ca.miss_m = (ca.secondary.position_m - ca.primary.position_m).norm();
        ca.relative_speed_mps = (ca.secondary.velocity_mps - ca.primary.velocity_mps).norm();
        events->push_back(ca);
      }
    }
    for (std::size_t j = 0; j < ephemerides.size(); ++j) {
      if (found[static_cast<std::size_t>(slot++)] > 0) {
        ClosestApproach ca;
        ca.object = n + static_cast<int>(j);
        ca.tca_s = t_root;
        ca.primary = {rp, vp};
        ca.secondary = ephemeris_at(j, t_root);
        ca.miss_m = (ca.secondary.position_m - ca.primary.position_m).norm();
        ca.relative_speed_mps = (ca.secondary.velocity_mps - ca.primary.velocity_mps).norm();
        events->push_back(ca);
      }
    }
  }

  // Advances CVODE to t_out; its last step ends exactly at stop_time (which lies at or beyond t_out, or
  // is infinite for none). When CVODE passes t_out, y is its interpolant there.
  void advance(double t_out, double stop_time, std::vector<ClosestApproach>* events) {
    if (t_out == t) return;
    if (motion) {
      std::vector<ClosestApproach> passed = motion->advance(t_out, primary, options.max_steps_per_call);
      if (events) events->insert(events->end(), passed.begin(), passed.end());
      t = t_out;
      states = motion->states();
      check_above_surface();
      return;
    }
    const int wanted = t_out > t ? 1 : -1;
    if (direction != 0 && wanted != direction) reinit();  // CVODE cannot turn back: restart here
    const double span = std::abs(t_out - t);
    if (direction == 0 && span <= 1e-9 * std::max(1.0, std::abs(t))) {
      tiny_step(t_out);
      return;
    }
    direction = wanted;
    // 6.4.1 has no CVodeClearStopTime and keeps an old stop time armed, so every call sets one; "none"
    // is a stop time far beyond the target.
    if (!std::isfinite(stop_time)) stop_time = t_out + direction * 1e12;
    // An earlier interpolated landing may have let CVODE step past this stop time already: the target
    // is then inside the last step and its interpolant is the answer (same order of accuracy).
    sunrealtype t_internal = t;
    check(CVodeGetCurrentTime(cvode.get(), &t_internal), "GetCurrentTime");
    if (direction * (stop_time - t_internal) < 0.0) stop_time = t_out + direction * 1e12;
    check(CVodeSetStopTime(cvode.get(), stop_time), "SetStopTime");
    double restarted_at_root = std::numeric_limits<double>::quiet_NaN();  // once per root at most
    while (true) {
      sunrealtype t_reached = t;
      last_error.clear();
      ephemeris_error.clear();
      const int flag = CVode(cvode.get(), t_out, y.get(), &t_reached, CV_NORMAL);
      if (flag == CV_ILL_INPUT && last_error.find("cvRcheck2") != std::string::npos &&
          t != restarted_at_root) {
        restarted_at_root = t;
        // CVODE 6.4.1 will not go on from a root whose switching function it finds zero again a hair
        // later ("root found at and very near t"; seen with four objects in one state, a minimum 1.3 s
        // after the start). Restarting at the root clears its root-finding history.
        check(CVodeGetDky(cvode.get(), t, 0, y.get()), "GetDky");
        reinit();
        direction = wanted;
        check(CVodeSetStopTime(cvode.get(), stop_time), "SetStopTime");
        continue;
      }
      check(flag, "integration", t_reached);
      t = t_reached;
      if (flag == CV_ROOT_RETURN) {
        record_roots(t_reached, events);
        continue;
      }
      break;
    }
    t = t_out;
    load_states();
    check_above_surface();
  }

  // Too short for CVODE to start (CV_TOO_CLOSE): a second-order Taylor step, exact to O(dt^3).
  void tiny_step(double t_out) {
    const double dt = t_out - t;
    for (int k = 0; k < n; ++k) {
      const Vec3 a = model.acceleration(states[k].position_m, states[k].velocity_mps, drag[k]);
      states[k].position_m += states[k].velocity_mps * dt + 0.5 * a * dt * dt;
      states[k].velocity_mps += a * dt;
    }
    t = t_out;
    refresh_ephemerides();
    write_states_to_y();
    reinit();
  }
};

Propagator::Propagator(ForceModel model, double t0_s, std::vector<CartesianState> states,
                       PropagatorOptions options, std::vector<DragProperties> drag)
    : impl_(std::make_unique<Impl>(std::move(model), options)) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("propagator options: " + why);
  if (states.empty()) throw std::invalid_argument("propagator needs at least one object");
  if (!std::isfinite(t0_s)) throw std::invalid_argument("initial epoch is not finite");
  for (std::size_t k = 0; k < states.size(); ++k) {
    if (!states[k].is_finite())
      throw std::invalid_argument("state of object " + std::to_string(k) + " is not finite");
  }
  if (drag.empty()) drag.assign(states.size(), impl_->model.default_drag());
  if (drag.size() != states.size()) {
    throw std::invalid_argument("drag properties given for " + std::to_string(drag.size()) +
                                " objects, states for " + std::to_string(states.size()));
  }
  Impl& s = *impl_;
  s.n = static_cast<int>(states.size());
  s.t = t0_s;
  s.states = std::move(states);
  s.drag = std::move(drag);
  s.check_above_surface();
  const ForceModel& m = s.model;
  if (moves_in_closed_form(m, options)) {
    try {
      s.motion = std::make_unique<detail::TwoBodyMotion>(
          s.states, t0_s, m.constants().mu_m3ps2, m.constants().radius_m, options.detect_surface_impact);
    } catch (const std::invalid_argument&) {
      s.motion.reset();  // an object on an open orbit: CVODE carries them all
    }
  }
  if (!s.motion) s.create();
}

Propagator::~Propagator() = default;
Propagator::Propagator(Propagator&&) noexcept = default;
Propagator& Propagator::operator=(Propagator&&) noexcept = default;

double Propagator::time_s() const { return impl_->t; }
int Propagator::object_count() const { return impl_->total(); }
const CartesianState& Propagator::state(int object) const {
  return impl_->states.at(static_cast<std::size_t>(object));
}
const std::vector<CartesianState>& Propagator::states() const { return impl_->states; }
const ForceModel& Propagator::force_model() const { return impl_->model; }
const PropagatorOptions& Propagator::options() const { return impl_->options; }

bool Propagator::analytic() const { return impl_->motion != nullptr; }

PropagatorStats Propagator::stats() const {
  PropagatorStats s;
  if (impl_->motion) {
    s.analytic = true;
    s.steps = impl_->motion->samples();
    s.rhs_evaluations = impl_->motion->evaluations();
    return s;
  }
  long value = 0;
  CVodeGetNumSteps(impl_->cvode.get(), &value);
  s.steps = value;
  CVodeGetNumRhsEvals(impl_->cvode.get(), &value);
  s.rhs_evaluations = value;
  CVodeGetNumGEvals(impl_->cvode.get(), &value);
  s.root_evaluations = value;
  s.reinits = impl_->reinits;
  return s;
}

void Propagator::watch_closest_approaches(int primary) {
  if (primary < 0 || primary >= impl_->n)
    throw std::out_of_range("primary object index out of range (it must be an integrated object)");
  impl_->primary = primary;
  if (!impl_->motion) impl_->arm_roots();
}

std::vector<ClosestApproach> Propagator::propagate_to(double t_s, Landing landing) {
  if (!std::isfinite(t_s)) throw std::invalid_argument("target epoch is not finite");
  std::vector<ClosestApproach> events;
  const double stop_time = landing == Landing::kExact ? t_s : std::numeric_limits<double>::infinity();
  impl_->advance(t_s, stop_time, &events);
  return events;
}

std::vector<ClosestApproach> Propagator::sample(std::span<const double> grid_s, const SampleVisitor& visit) {
  std::vector<ClosestApproach> events;
  if (grid_s.empty()) return events;
  const double sign = grid_s.back() >= impl_->t ? 1.0 : -1.0;
  double previous = impl_->t;
  for (double g : grid_s) {
    if (!std::isfinite(g) || sign * (g - previous) < 0.0) {
      throw std::invalid_argument("sample grid must be finite and monotone from the current epoch");
    }
    previous = g;
  }
  for (double g : grid_s) {
    impl_->advance(g, grid_s.back(), &events);
    if (visit) visit(g, impl_->states);
  }
  return events;
}

void Propagator::add_ephemeris_object(Ephemeris state_at) {
  Impl& s = *impl_;
  if (s.motion) {
    throw std::logic_error(
        "ephemeris objects need CVODE: the objects move in closed form (use Method::kNumerical)");
  }
  if (!state_at) throw std::invalid_argument("ephemeris object without a function");
  s.ephemerides.push_back(std::move(state_at));
  s.states.push_back({});
  try {
    s.states.back() = s.ephemeris_at(s.ephemerides.size() - 1, s.t);
  } catch (...) {
    s.ephemerides.pop_back();
    s.states.pop_back();
    throw;
  }
  if (s.primary >= 0) s.arm_roots();
}

void Propagator::apply_burn(int object, const Vec3& dv_inertial_mps) {
  if (object >= impl_->n && object < impl_->total())
    throw std::invalid_argument("object " + std::to_string(object) +
                                " moves by its ephemeris: it cannot burn");
  if (object < 0 || object >= impl_->n) throw std::out_of_range("object index out of range");
  if (!dv_inertial_mps.allFinite()) throw std::invalid_argument("burn delta-v is not finite");
  Impl& s = *impl_;
  if (s.motion) {
    s.motion->apply_burn(object, dv_inertial_mps);
    s.states = s.motion->states();
    return;
  }
  s.states[static_cast<std::size_t>(object)].velocity_mps += dv_inertial_mps;
  Eigen::Map<Vec3>(s.data() + kStateSize * object + 3) =
      s.states[static_cast<std::size_t>(object)].velocity_mps;
  s.reinit();
}

Mat6 Propagator::stm(int object) const {
  if (!impl_->options.compute_stm) throw std::logic_error("the state-transition matrix was not requested");
  if (object < 0 || object >= impl_->n) throw std::out_of_range("object index out of range");
  return Eigen::Map<const Mat6>(impl_->data() + kStateSize * impl_->n + kStmSize * object);
}

void Propagator::reset_stm() {
  if (!impl_->options.compute_stm) throw std::logic_error("the state-transition matrix was not requested");
  impl_->set_stm_identity();
  impl_->reinit();
}

std::vector<ClosestApproach> find_conjunctions(const ForceModel& model, double t0_s,
                                               const std::vector<CartesianState>& states, double t_end_s,
                                               int primary, const ConjunctionScreening& screening,
                                               const PropagatorOptions& options) {
  if (!(t_end_s >= t0_s)) throw std::invalid_argument("screening window ends before it starts");
  Propagator propagator(model, t0_s, states, options);
  propagator.watch_closest_approaches(primary);
  std::vector<ClosestApproach> all = propagator.propagate_to(t_end_s + screening.end_margin_s);
  std::vector<ClosestApproach> kept;
  for (const ClosestApproach& ca : all) {
    if (ca.miss_m < screening.screening_distance_m) kept.push_back(ca);
  }
  return kept;
}

}  // namespace cambench
