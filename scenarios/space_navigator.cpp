#include "cambench/scenarios/space_navigator.h"

#include "cambench/base/files.h"
#include "cambench/base/format.h"
#include "cambench/base/spec_string.h"
#include "text_file.h"

namespace cambench {
namespace {

class Reader {
 public:
  Reader(std::string_view text, std::string source) : source_(std::move(source)) {
    for (const std::string_view line : split(text, '\n')) lines_.push_back(detail::trim_line(line));
    while (!lines_.empty() && lines_.back().empty()) lines_.pop_back();  // the final newline, or none
  }

  SpaceNavigatorFile read() {
    SpaceNavigatorFile f;
    f.source = source_;
    const std::vector<double> window = numbers(0, {"start_mjd2000", "end_mjd2000"});
    f.start_mjd2000 = window[0];
    f.end_mjd2000 = window[1];
    if (!(f.end_mjd2000 > f.start_mjd2000)) fail(1, "end_mjd2000", "the window ends before it starts");
    if (line(1) != "osc") fail(2, "element type", "expected 'osc', got " + quoted_value(line(1)));
    constexpr std::size_t kLinesPerObject = 5;
    for (std::size_t first = 2; first < lines_.size(); first += kLinesPerObject) {
      if (first + kLinesPerObject > lines_.size()) {
        fail(static_cast<int>(lines_.size()), "object " + quoted_value(line(first)),
             "incomplete: an object takes 5 lines (name, epoch, elements, mu/radii, fuel), the file ends "
             "after " +
                 std::to_string(lines_.size() - first));
      }
      f.objects.push_back(object(first));
    }
    if (f.objects.empty()) fail(static_cast<int>(lines_.size()), "objects", "the file has no objects");
    if (f.objects.front().name != "PROTECTED") {
      fail(f.objects.front().first_line, "name",
           "the first object must be PROTECTED, got " + quoted_value(f.objects.front().name));
    }
    return f;
  }

 private:
  [[noreturn]] void fail(int line_number, const std::string& field, const std::string& why) const {
    throw SpaceNavigatorError(source_ + ":" + std::to_string(line_number) + ": " + field + ": " + why);
  }

  std::string_view line(std::size_t index) const {
    if (index >= lines_.size()) fail(static_cast<int>(lines_.size()), "file", "ends early (truncated)");
    return lines_[index];
  }

  // The comma-separated finite numbers of one line, exactly as many as `names`.
  std::vector<double> numbers(std::size_t index, const std::vector<std::string>& names) const {
    const std::string_view text = line(index);
    const int line_number = static_cast<int>(index) + 1;
    std::vector<std::string_view> fields = split(text, ',');
    for (std::string_view& f : fields) f = detail::trim_line(f);
    if (fields.size() != names.size()) {
      fail(line_number, join_names(names),
           "expected " + std::to_string(names.size()) + " comma-separated fields, got " +
               std::to_string(fields.size()));
    }
    std::vector<double> values;
    for (std::size_t k = 0; k < fields.size(); ++k) {
      try {
        values.push_back(parse_finite_double(fields[k], names[k]));
      } catch (const std::invalid_argument&) {
        fail(line_number, names[k], quoted_value(fields[k]) + " is not a finite number");
      }
    }
    return values;
  }

  SpaceNavigatorObject object(std::size_t first) const {
    SpaceNavigatorObject o;
    o.first_line = static_cast<int>(first) + 1;
    o.name = std::string(line(first));
    if (o.name.empty()) fail(o.first_line, "name", "empty object name");
    o.epoch_mjd2000 = numbers(first + 1, {"epoch_mjd2000"})[0];
    const std::vector<double> el = numbers(first + 2, {"a", "e", "i", "RAAN", "argp", "M"});
    o.elements = {el[0], el[1], el[2], el[3], el[4], el[5]};
    const int elements_line = static_cast<int>(first) + 3;
    if (!(o.elements.a_m > 0.0)) fail(elements_line, "a", "semi-major axis must be positive");
    if (!(o.elements.e >= 0.0 && o.elements.e < 1.0))
      fail(elements_line, "e", "eccentricity must be in [0, 1)");
    const std::vector<double> phys = numbers(first + 3, {"mu_central", "mu_self", "radius", "safe_radius"});
    o.mu_central_m3ps2 = phys[0];
    o.mu_self_m3ps2 = phys[1];
    o.radius_m = phys[2];
    o.safe_radius_m = phys[3];
    const int phys_line = static_cast<int>(first) + 4;
    if (!(o.mu_central_m3ps2 > 0.0)) fail(phys_line, "mu_central", "must be positive");
    if (!(o.radius_m > 0.0)) fail(phys_line, "radius", "must be positive");
    if (o.safe_radius_m < 0.0) fail(phys_line, "safe_radius", "must not be negative");
    o.fuel_mps = numbers(first + 4, {"fuel"})[0];
    if (o.fuel_mps < 0.0) fail(static_cast<int>(first) + 5, "fuel", "must not be negative");
    return o;
  }

  std::string source_;
  std::vector<std::string_view> lines_;
};

}  // namespace

SpaceNavigatorFile parse_space_navigator(std::string_view text, const std::string& source) {
  if (starts_with_byte_order_mark(text))
    throw SpaceNavigatorError(source + ":1: " + std::string(kByteOrderMarkMessage));
  return Reader(text, source).read();
}

SpaceNavigatorFile read_space_navigator_file(const std::string& path) {
  // A CDM or a scenario file is kilobytes: anything past 16 MiB is not one (or a device).
  std::optional<std::string> text;
  try {
    text = read_text_file(path, std::uintmax_t{16} << 20);
  } catch (const std::runtime_error& e) {
    throw SpaceNavigatorError(e.what());
  }
  if (!text) throw SpaceNavigatorError(path + ": cannot open the file");
  return parse_space_navigator(*text, path);
}

}  // namespace cambench
