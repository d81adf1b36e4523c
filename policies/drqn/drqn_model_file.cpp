// Model files (design §11): writing them in PyTorch's state_dict layout, and DrqnModel, a file loaded
// with its checks, acting on feature vectors.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // Eigen's AVX-512 code, see lstm_q_network.cpp
#endif

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "cambench/base/files.h"
#include "cambench/base/random.h"
#include "cambench/base/spec_string.h"
#include "cambench/drqn/model_file.h"
#include "cambench/env/discrete_actions.h"
#include "hyperparameters.h"
#include "inputs.h"

namespace cambench {

namespace {

using Json = nlohmann::json;
using drqn::LstmQParameters;
using drqn::LstmState;
using drqn::MatrixX;

constexpr const char* kModelSchema = "cambench.drqn/1";
// The environment keys that decide what the features are; the others (noise, presets) may differ
// between training and evaluation. A key a model file lacks (written before the key existed) had its
// default value.
constexpr std::array<const char*, 3> kFeatureKeys{"obs", "feature_slots", "deviation_clip"};

std::string float_text(float v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", static_cast<double>(v));  // 9 digits round-trip a float
  return buffer;
}

// PyTorch layout: a 2-D array as a list of rows, a 1-D one as a flat list.
std::string state_dict_text(LstmQParameters<float> p) {  // by value: views() needs a mutable one
  std::string out = "{";
  bool first_array = true;
  for (const auto& v : p.views()) {
    out += first_array ? "\n    \"" : ",\n    \"";
    first_array = false;
    out += v.name;
    out += "\": ";
    Eigen::Map<const MatrixX<float>> m(v.data, v.rows, v.cols);
    const bool matrix = v.matrix;
    out += "[";
    for (Eigen::Index r = 0; r < v.rows; ++r) {
      if (r > 0) out += matrix ? ",\n      " : ",";
      if (matrix) {
        out += "[";
        for (Eigen::Index c = 0; c < v.cols; ++c) {
          if (c > 0) out += ",";
          out += float_text(m(r, c));
        }
        out += "]";
      } else {
        out += float_text(m(r, 0));
      }
    }
    out += "]";
  }
  out += "\n  }";
  return out;
}

// "[rows x cols]" or "[rows]" (appended piecewise: GCC 12 warns falsely on "[" + std::string).
std::string shape_text(Eigen::Index rows, Eigen::Index cols, bool matrix) {
  std::string s(1, '[');
  s += std::to_string(rows);
  if (matrix) {
    s += " x ";
    s += std::to_string(cols);
  }
  s += ']';
  return s;
}

}  // namespace

std::string drqn::model_file_text(const LstmQParameters<float>& p, const EnvironmentOptions& environment,
                                  const DrqnOptions& options, std::string_view training_json) {
  Json j;
  j["schema"] = kModelSchema;
  j["state_dict"] = "@STATE_DICT@";
  j["architecture"] = {{"input_size", p.input_size()},
                       {"hidden_size", p.hidden_size()},
                       {"action_count", p.action_count()},
                       {"layers",
                        "torch.nn.LSTM(input_size, hidden_size) + torch.nn.Linear(hidden_size, "
                        "action_count) on the LSTM's output; gate order i, f, g, o"}};
  j["actions"] = {
      {"values", kDiscreteActionValues},
      {"index", "((iR * 5 + iT) * 5 + iN) * 5 + iWait"},
      {"units", "dv m/s in the environment's dv frame; wait days (0: one base step, < 0: coast)"}};
  Json env = Json::object();
  for (const auto& [key, value] : environment.key_values()) env[key] = value;
  // The environment's features; with prev_action the network takes 5 more inputs (drqn/inputs.h).
  const int count = p.input_size() - (options.previous_action_input ? drqn::kPreviousActionInputs : 0);
  j["features"] = {{"count", count}, {"environment", std::move(env)}};
  j["hyperparameters"] = drqn::hyperparameters_json(options);
  j["training"] = training_json.empty() ? Json::object() : Json::parse(training_json);
  j["evaluation"] = "greedy: epsilon 0, the first best action among ties";
  std::string text = j.dump(2);
  const std::string placeholder = "\"@STATE_DICT@\"";
  text.replace(text.find(placeholder), placeholder.size(), state_dict_text(p));
  return text + "\n";
}

namespace {

// A model file's contents, shared by every DrqnModel loaded from it (a benchmark builds one policy per
// episode).
struct LoadedModel {
  LstmQParameters<float> parameters;
  std::vector<std::pair<std::string, std::string>> environment;
  bool previous_action = false;  // hyperparameters.prev_action (absent in older files: 0)
  std::vector<int> actions;      // hyperparameters.actions (absent in older files: all)
  std::string hash;
};

}  // namespace

// A model's weights (shared) and its own recurrent state and buffers.
struct DrqnModel::Impl {
  explicit Impl(std::shared_ptr<const LoadedModel> m)
      : loaded(std::move(m)),
        state(LstmState<float>::zeros(loaded->parameters.hidden_size(), 1)),
        input(MatrixX<float>::Zero(loaded->parameters.input_size(), 1)),
        q(static_cast<std::size_t>(loaded->parameters.action_count()), 0.0F) {}
  std::shared_ptr<const LoadedModel> loaded;
  LstmState<float> state;
  MatrixX<float> input;
  std::vector<float> q;
};

DrqnModel::DrqnModel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DrqnModel::~DrqnModel() = default;
DrqnModel::DrqnModel(DrqnModel&&) noexcept = default;
DrqnModel& DrqnModel::operator=(DrqnModel&&) noexcept = default;

namespace {

// "FILE: field 'WHERE' WHAT", the loader's one error form.
[[noreturn]] void field_error(const std::string& path, std::string_view where, std::string_view what) {
  std::string m = path;
  m += ": field '";
  m += where;
  m += "' ";
  m += what;
  throw std::runtime_error(m);
}

// A field of a model file, or a runtime_error naming it ("where" is its parent's path and a dot).
const Json& model_field(const Json& parent, const char* name, const std::string& where,
                        const std::string& path) {
  if (!parent.is_object() || !parent.contains(name))
    throw std::runtime_error(path + ": field '" + where + name + "' is missing");
  return parent.at(name);
}

// The network's weights from `state_dict`, each tensor checked for its shape and for finite numbers
// within float's range.
void read_state_dict(const Json& dict, const std::string& path, LstmQParameters<float>* parameters) {
  for (const auto& v : parameters->views()) {
    const std::string where = std::string("state_dict.") + v.name;
    const Json& a = model_field(dict, v.name, "state_dict.", path);
    Eigen::Map<MatrixX<float>> out(v.data, v.rows, v.cols);
    const bool matrix = v.matrix;
    const std::string shape = shape_text(v.rows, v.cols, matrix);
    if (!a.is_array() || static_cast<Eigen::Index>(a.size()) != v.rows)
      field_error(path, where, "must have shape " + shape);
    for (Eigen::Index r = 0; r < v.rows; ++r) {
      const Json& row = a[static_cast<std::size_t>(r)];
      const bool row_ok = !matrix || (row.is_array() && static_cast<Eigen::Index>(row.size()) == v.cols);
      for (Eigen::Index c = 0; c < v.cols; ++c) {
        const Json* x = !row_ok ? nullptr : matrix ? &row[static_cast<std::size_t>(c)] : &row;
        // The network computes in float: a finite double past float's range would load as inf and
        // give Q-values inf or NaN, so it is refused like a string.
        if (!x || !x->is_number() || !(std::abs(x->get<double>()) <= std::numeric_limits<float>::max())) {
          std::string what = "row ";
          what += std::to_string(r);
          what += matrix ? ": expected " + std::to_string(v.cols) + " finite numbers within float's range"
                         : std::string(": expected a finite number within float's range");
          what += " (shape ";
          what += shape;
          what += ')';
          field_error(path, where, what);
        }
        out(r, c) = static_cast<float>(x->get<double>());
      }
    }
  }
}

std::shared_ptr<LoadedModel> parse_model_file(std::string_view text, const std::string& path) {
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::exception& e) {  // parse_error, and out_of_range for a number past double
    throw std::runtime_error(path + ": not JSON (" + e.what() + ")");
  }
  const auto field = [&](const Json& parent, const char* name, const std::string& where) -> const Json& {
    return model_field(parent, name, where, path);
  };
  const auto integer = [&](const Json& parent, const char* name, const std::string& where) {
    const Json& v = field(parent, name, where);
    if (!v.is_number_integer() || v.get<long long>() < 1 || v.get<long long>() > 1000000)
      throw std::runtime_error(path + ": field '" + where + name + "' must be a positive integer");
    return v.get<int>();
  };
  const Json& schema = field(j, "schema", "");
  if (!schema.is_string() || schema.get<std::string>() != kModelSchema)
    throw std::runtime_error(path + ": field 'schema' must be \"" + kModelSchema + "\"");
  const Json& arch = field(j, "architecture", "");
  const int inputs = integer(arch, "input_size", "architecture.");
  const int hidden = integer(arch, "hidden_size", "architecture.");
  const int actions = integer(arch, "action_count", "architecture.");
  if (actions != kDiscreteActionCount)
    throw std::runtime_error(path + ": field 'architecture.action_count' must be " +
                             std::to_string(kDiscreteActionCount));
  auto loaded = std::make_shared<LoadedModel>();
  loaded->parameters = LstmQParameters<float>::zeros(inputs, hidden, actions);
  read_state_dict(field(j, "state_dict", ""), path, &loaded->parameters);
  const Json& features = field(j, "features", "");
  const Json& env = field(features, "environment", "features.");
  if (!env.is_object()) throw std::runtime_error(path + ": field 'features.environment' must be an object");
  for (const auto& [key, value] : env.items()) {
    if (!value.is_string()) field_error(path, "features.environment." + key, "must be a string");
    loaded->environment.emplace_back(key, value.get<std::string>());
  }
  const Json* hyper = j.contains("hyperparameters") ? &j.at("hyperparameters") : nullptr;
  if (hyper && hyper->is_object() && hyper->contains("prev_action")) {
    const Json& p = hyper->at("prev_action");
    if (!p.is_number_integer() || (p.get<int>() != 0 && p.get<int>() != 1))
      field_error(path, "hyperparameters.prev_action", "must be 0 or 1");
    loaded->previous_action = p.get<int>() == 1;
  }
  if (hyper && hyper->is_object() && hyper->contains("actions")) {
    const Json& a = hyper->at("actions");
    if (!a.is_string()) field_error(path, "hyperparameters.actions", "must be a string");
    try {
      loaded->actions = parse_action_set(a.get<std::string>(), "actions");
    } catch (const std::invalid_argument& e) {
      field_error(path, "hyperparameters.actions", e.what());
    }
  }
  const int count = inputs - (loaded->previous_action ? drqn::kPreviousActionInputs : 0);
  if (integer(features, "count", "features.") != count) {
    throw std::runtime_error(
        path + ": field 'features.count' differs from architecture.input_size" +
        std::string(loaded->previous_action ? " less the 5 previous-action inputs" : ""));
  }
  loaded->hash = hex64(fnv1a64(text));
  return loaded;
}

// A model is a file, looked up again by its size and time (DrqnModel::load's cache): a pipe or a
// device is refused before a byte is read.
std::string read_model_text(const std::string& path) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
    throw std::runtime_error(path +
                             ": not a regular file (a directory, a pipe or a device): a model is a file");
  return read_file(path);
}

}  // namespace

LstmQParameters<float> drqn::read_model_parameters(const std::string& path) {
  return parse_model_file(read_model_text(path), path)->parameters;
}

DrqnModel DrqnModel::load(const std::string& path) {
  // Cached by path, size and modification time: parsing a model takes milliseconds.
  namespace fs = std::filesystem;
  static std::mutex mutex;
  static std::map<std::string, std::pair<std::string, std::shared_ptr<const LoadedModel>>> cache;
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  const auto mtime = fs::last_write_time(path, ec);
  const std::string key =
      ec ? std::string() : std::to_string(size) + "@" + std::to_string(mtime.time_since_epoch().count());
  if (!key.empty()) {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto it = cache.find(path);
    if (it != cache.end() && it->second.first == key)
      return DrqnModel(std::make_unique<Impl>(it->second.second));
  }
  std::shared_ptr<const LoadedModel> loaded = parse_model_file(read_model_text(path), path);
  if (!key.empty()) {
    const std::lock_guard<std::mutex> lock(mutex);
    cache.insert_or_assign(path, std::make_pair(key, loaded));
  }
  return DrqnModel(std::make_unique<Impl>(std::move(loaded)));
}

DrqnModel DrqnModel::parse(std::string_view text, const std::string& path) {
  return DrqnModel(std::make_unique<Impl>(parse_model_file(text, path)));
}

bool DrqnModel::previous_action_input() const { return impl_->loaded->previous_action; }
const std::vector<int>& DrqnModel::actions() const { return impl_->loaded->actions; }

int DrqnModel::input_size() const { return impl_->loaded->parameters.input_size(); }
int DrqnModel::hidden_size() const { return impl_->loaded->parameters.hidden_size(); }
int DrqnModel::action_count() const { return impl_->loaded->parameters.action_count(); }
const std::vector<std::pair<std::string, std::string>>& DrqnModel::environment() const {
  return impl_->loaded->environment;
}
const std::string& DrqnModel::file_hash() const { return impl_->loaded->hash; }

std::string DrqnModel::feature_mismatch(const EnvironmentOptions& options) const {
  std::string out;
  const auto now = options.key_values();
  const auto defaults = EnvironmentOptions{}.key_values();
  for (const char* key : kFeatureKeys) {
    std::string trained = "(absent)";
    for (const auto& [k, v] : defaults) {
      if (k == key) trained = v;
    }
    for (const auto& [k, v] : environment()) {
      if (k == key) trained = v;
    }
    for (const auto& [k, v] : now) {
      if (k == key && v != trained) {
        if (!out.empty()) out += ", ";
        out += key;
        out += '=';
        out += v;
        out += " (trained with ";
        out += trained;
        out += ')';
      }
    }
  }
  return out;
}

void DrqnModel::reset_state() { impl_->state = LstmState<float>::zeros(hidden_size(), 1); }

const std::vector<float>& DrqnModel::step(const std::vector<double>& features) {
  Impl& m = *impl_;
  if (static_cast<int>(features.size()) != input_size()) {
    throw std::invalid_argument("drqn model: " + std::to_string(features.size()) +
                                " features given, the model takes " + std::to_string(input_size()));
  }
  for (int k = 0; k < input_size(); ++k)
    m.input(k, 0) = static_cast<float>(features[static_cast<std::size_t>(k)]);
  const LstmQParameters<float>& p = m.loaded->parameters;
  drqn::lstm_step(p, m.input, &m.state);
  Eigen::Map<drqn::VectorX<float>> q(m.q.data(), action_count());
  q.noalias() = p.head_weight * m.state.h.col(0);
  q += p.head_bias;
  return m.q;
}

int DrqnModel::greedy_action() const {
  if (actions().empty()) return argmax(impl_->q.data(), action_count());
  return feasible_argmax(impl_->q.data(), std::numeric_limits<double>::infinity(), actions());
}

std::string drqn::q_values_csv(DrqnModel& model, std::string_view rows, const std::string& source) {
  const auto float_text = [](float v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.9g", static_cast<double>(v));
    return std::string(buffer);
  };
  std::string out = "row,greedy_action";
  for (int a = 0; a < model.action_count(); ++a) out += ",q" + std::to_string(a);
  out += "\n";
  int line_number = 0;
  int row = 0;
  for (std::string_view line : split(rows, '\n')) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.find_first_not_of(" \t") == std::string_view::npos) continue;
    const std::vector<std::string_view> fields = split(line, ',');
    std::vector<double> features;
    features.reserve(fields.size());
    bool numbers = true;
    std::string error;
    for (std::size_t k = 0; k < fields.size(); ++k) {
      try {
        features.push_back(parse_finite_double(fields[k], "field " + std::to_string(k + 1)));
      } catch (const std::invalid_argument& e) {
        numbers = false;
        if (error.empty()) error = e.what();
      }
    }
    // A header: a first line of names only. One with numbers among its fields is a row with an error.
    if (!numbers && features.empty() && line_number == 1) continue;
    const std::string where = source + ":" + std::to_string(line_number) + ": ";
    if (!numbers) throw std::invalid_argument(where + error);
    if (static_cast<int>(features.size()) != model.input_size()) {
      throw std::invalid_argument(where + std::to_string(features.size()) + " fields, the model takes " +
                                  std::to_string(model.input_size()) + " features");
    }
    const std::vector<float>& q = model.step(features);
    out += std::to_string(row) + "," + std::to_string(model.greedy_action());
    for (float v : q) {
      out += ',';
      out += float_text(v);
    }
    out += "\n";
    ++row;
  }
  if (row == 0)
    throw std::invalid_argument(source + ": no feature rows (comma-separated numbers, one row per decision)");
  return out;
}

}  // namespace cambench
