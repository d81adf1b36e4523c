#include "cambench/astro/build_info.h"

#include <sundials/sundials_config.h>

#include <Eigen/Core>

namespace cambench {

std::vector<std::pair<std::string, std::string>> library_versions() {
  return {{"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                        std::to_string(EIGEN_MINOR_VERSION)},
          {"sundials", SUNDIALS_VERSION}};
}

}  // namespace cambench
