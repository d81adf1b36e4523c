#include "cambench/astro/force_model.h"

#include <stdexcept>
#include <unsupported/Eigen/AutoDiff>

#include "cambench/base/format.h"
#include "cambench/base/spec_string.h"
#include "force_model_eval.h"

namespace cambench {

ForceModel::ForceModel(Constants constants, int zonal_degree, bool drag, DragProperties default_drag)
    : constants_(std::move(constants)),
      zonal_degree_(zonal_degree),
      drag_(drag),
      default_drag_(default_drag) {
  if (zonal_degree_ < 0 || zonal_degree_ > Constants::kMaxZonalDegree || zonal_degree_ == 1) {
    throw std::invalid_argument("zonal degree must be 0 (point mass) or 2.." +
                                std::to_string(Constants::kMaxZonalDegree));
  }
  if (!(constants_.mu_m3ps2 > 0.0) || !std::isfinite(constants_.mu_m3ps2)) {
    throw std::invalid_argument("mu must be positive and finite");
  }
  if (!(constants_.radius_m > 0.0) || !std::isfinite(constants_.radius_m)) {
    throw std::invalid_argument("Earth radius must be positive and finite");
  }
  if (!(default_drag_.cd >= 0.0) || !(default_drag_.area_to_mass_m2pkg >= 0.0) ||
      !std::isfinite(default_drag_.cd) || !std::isfinite(default_drag_.area_to_mass_m2pkg)) {
    throw std::invalid_argument("drag cd and area_to_mass must be finite and non-negative");
  }
}

std::vector<std::string> ForceModel::term_names() { return {"two-body", "j2", "zonal", "drag"}; }

ForceModel ForceModel::parse(std::string_view text, const Constants& constants) {
  int degree = -1;
  bool drag = false;
  DragProperties drag_props;
  const auto set_gravity = [&](int d, const std::string& term) {
    if (degree >= 0) {
      throw std::invalid_argument("force model " + quoted_value(text) + ": more than one gravity term (" +
                                  quoted_value(term) + "); use one of two-body, j2, zonal");
    }
    degree = d;
  };
  std::vector<Spec> terms;
  try {
    terms = parse_spec_sum(text);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("force model: " + std::string(e.what()));
  }
  for (const Spec& term : terms) {
    if (term.name == "two-body") {
      (void)SpecParams(term, {});
      set_gravity(0, term.name);
    } else if (term.name == "j2") {
      (void)SpecParams(term, {});
      set_gravity(2, term.name);
    } else if (term.name == "zonal") {
      const SpecParams params(term, {"degree"});
      const long long d = params.get_integer("degree", Constants::kMaxZonalDegree);
      if (d < 2 || d > Constants::kMaxZonalDegree) {
        throw std::invalid_argument("zonal(degree=" + std::to_string(d) + "): degree must be 2.." +
                                    std::to_string(Constants::kMaxZonalDegree));
      }
      set_gravity(static_cast<int>(d), term.name);
    } else if (term.name == "drag") {
      if (drag) throw std::invalid_argument("force model " + quoted_value(text) + ": 'drag' given twice");
      const SpecParams params(term, {"cd", "area_to_mass"});
      drag = true;
      drag_props.cd = params.get_double("cd", drag_props.cd);
      drag_props.area_to_mass_m2pkg = params.get_double("area_to_mass", drag_props.area_to_mass_m2pkg);
    } else {
      throw std::invalid_argument("unknown force model term " + quoted_value(term.name) +
                                  " (valid: " + join_names(term_names()) + ")");
    }
  }
  return ForceModel(constants, degree < 0 ? 0 : degree, drag, drag_props);
}

std::string ForceModel::spec() const {
  std::string s = zonal_degree_ == 0   ? "two-body"
                  : zonal_degree_ == 2 ? "j2"
                                       : "zonal(degree=" + std::to_string(zonal_degree_) + ")";
  if (drag_) {
    Spec d{"drag",
           {{"cd", format_double(default_drag_.cd)},
            {"area_to_mass", format_double(default_drag_.area_to_mass_m2pkg)}}};
    s += '+';  // appended separately: "+" + string trips a known false -Wrestrict of GCC 12
    s += d.to_string();
  }
  return s;
}

Vec3 ForceModel::acceleration(const Vec3& r, const Vec3& v, const DragProperties& drag) const {
  return detail::total_acceleration<double>(*this, drag, r, v);
}

void ForceModel::acceleration_jacobian(const Vec3& r, const Vec3& v, const DragProperties& drag, Vec3* a,
                                       Mat3* d_position, Mat3* d_velocity) const {
  using AD = Eigen::AutoDiffScalar<Vec6>;
  Eigen::Matrix<AD, 3, 1> r_ad, v_ad;
  for (int k = 0; k < 3; ++k) {
    r_ad[k] = AD(r[k], 6, k);
    v_ad[k] = AD(v[k], 6, 3 + k);
  }
  const Eigen::Matrix<AD, 3, 1> a_ad = detail::total_acceleration<AD>(*this, drag, r_ad, v_ad);
  for (int i = 0; i < 3; ++i) {
    if (a) (*a)[i] = a_ad[i].value();
    for (int j = 0; j < 3; ++j) {
      if (d_position) (*d_position)(i, j) = a_ad[i].derivatives()[j];
      if (d_velocity) (*d_velocity)(i, j) = a_ad[i].derivatives()[3 + j];
    }
  }
}

double atmosphere_density_kgpm3(double altitude_m) {
  const detail::AtmosphereBand& band = detail::atmosphere_band(altitude_m);
  return band.density_kgpm3 * std::exp(-(altitude_m - band.base_altitude_m) / band.scale_height_m);
}

}  // namespace cambench
