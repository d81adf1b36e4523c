// What the extension module's files share: each binds one part of the C++ API (banks, environments,
// policies and runs) into the module `cambench._native`.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cambench/env/environment.h"
#include "cambench/env/scenario.h"

namespace cambench::python {

namespace py = pybind11;

// A bank held by Python: shared and never changed, so that environments and runs keep using it after
// the Python object is gone.
struct Bank {
  std::shared_ptr<const std::vector<Scenario>> scenarios;
  std::string name;  // the file it was read from, or what made it
};

// `env={...}` as the C++ key=value overrides: str values as written, bools as on/off, numbers in
// Python's shortest round-trip form; anything else is a TypeError naming the key.
std::vector<std::pair<std::string, std::string>> overrides_from(const py::dict& env);
// A preset with overrides, checked; a ValueError naming the key when wrong.
EnvironmentOptions environment_from(const std::string& preset, const py::dict& env);

// The integer an object stands for (int, numpy integer: anything with __index__ that answers), or
// nothing (floats, bools, arrays of more than one element, __index__ that raises). Raises
// OverflowError beyond 64 bits.
std::optional<long long> integer_of(const py::handle& value);

// A copy of a C++ vector as a 1-D numpy array (one memcpy).
py::array_t<double> to_array(const std::vector<double>& values);
py::array_t<double> to_array(const Vec3& vector);           // (3,)
py::array_t<double> to_array(const CartesianState& state);  // (6,): position then velocity
// (n, 6): one state a row, position then velocity.
py::array_t<double> to_array(const std::vector<CartesianState>& states);
// (n, 6, 6): the matrices, row-major as numpy keeps them.
py::array_t<double> to_array(const std::vector<Mat6>& matrices);

// An action from Python: an integer index of the paper's grid, or 4 numbers (dv_R, dv_T, dv_N in the
// environment's dv frame [m/s], wait [s]). Raises TypeError/ValueError naming what was expected.
Action action_from(const py::handle& action, bool allow_index, bool allow_vector);

// What a Python exception says on one line ("ValueError: ..."), without the traceback, for a row's
// message or a command-line error.
std::string python_error_text(const py::error_already_set& e);

void bind_banks(py::module_& m);
void bind_observations(py::module_& m);
void bind_environments(py::module_& m);
void bind_policies(py::module_& m);

}  // namespace cambench::python
