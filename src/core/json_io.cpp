#include "core/json_io.h"
#include "core/text_file.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "core/checks.h"
#include "core/errors.h"

namespace maglev {

Json parse_json(std::string_view text, std::string_view where, const JsonLimits& limits) {
  const std::string w(where);
  if (text.size() > limits.max_bytes)
    throw InvalidInput("larger than " + std::to_string(limits.max_bytes) + " bytes, " + w);
  bool too_deep = false;
  std::string duplicate;
  // The keys seen so far in each open object, innermost last.
  std::vector<std::set<std::string>> keys;
  // nlohmann's parser is iterative; the callback watches the depth, so that an absurdly nested
  // document is refused instead of being built, and the keys of each object, so that a
  // duplicate key is refused instead of the last value silently winning (RFC 8259 §4 leaves its
  // meaning open).
  auto watch = [&](int depth, Json::parse_event_t event, Json& parsed) {
    if (depth > limits.max_depth) too_deep = true;
    switch (event) {
      case Json::parse_event_t::object_start:
        keys.emplace_back();
        break;
      case Json::parse_event_t::object_end:
        if (!keys.empty()) keys.pop_back();
        break;
      case Json::parse_event_t::key:
        if (!keys.empty() && !keys.back().insert(parsed.get<std::string>()).second)
          duplicate = parsed.get<std::string>();
        break;
      default:
        break;
    }
    return !too_deep && duplicate.empty();
  };
  Json j;
  try {
    j = Json::parse(text.begin(), text.end(), watch, /*allow_exceptions=*/true,
                    /*ignore_comments=*/false);
  } catch (const Json::exception& e) {
    std::string msg = e.what();
    // nlohmann's messages start "[json.exception.parse_error.101] parse error at line 1, ..."
    auto pos = msg.find("] ");
    if (pos != std::string::npos) msg = msg.substr(pos + 2);
    // the parser's own text is kept; the input it quotes ("last read: '...'") is capped
    const auto quoted = msg.find("; last read: '");
    if (quoted != std::string::npos) {
      const std::size_t from = quoted + 14;
      const std::string read = msg.substr(from, msg.size() - from - (msg.back() == '\'' ? 1 : 0));
      msg = msg.substr(0, from) + capped_text(read, 40) + "'";
    }
    throw InvalidInput("invalid JSON: " + capped_text(msg, 400) + ", " + w);
  }
  if (too_deep)
    throw InvalidInput("JSON nested deeper than " + std::to_string(limits.max_depth) + " levels, " +
                       w);
  if (!duplicate.empty())
    throw InvalidInput("duplicate key \"" + capped_text(duplicate) + "\" in a JSON object, " + w);
  return j;
}

Json read_json_file(const std::string& path, const JsonLimits& limits) {
  return parse_json(read_text_file(path, limits.max_bytes), path, limits);
}

double number_from_json(const Json& j, std::string_view where) {
  if (!j.is_number()) throw InvalidInput("expected a number, " + std::string(where));
  const double x = j.get<double>();
  if (!std::isfinite(x)) throw InvalidInput("number is not finite, " + std::string(where));
  return x;
}

Matrix matrix_from_json(const Json& j, std::string_view where, Eigen::Index empty_rows,
                        Eigen::Index empty_cols) {
  const std::string w(where);
  if (!j.is_array()) throw InvalidInput("expected an array of rows, " + w);
  if (j.empty()) return Matrix::Zero(empty_rows, empty_cols);
  const auto rows = static_cast<Eigen::Index>(j.size());
  if (!j[0].is_array())
    throw InvalidInput("row 0 is not an array (matrices are arrays of rows), " + w);
  const auto cols = static_cast<Eigen::Index>(j[0].size());
  Matrix m(rows, cols);
  for (Eigen::Index r = 0; r < rows; ++r) {
    const Json& row = j[static_cast<std::size_t>(r)];
    if (!row.is_array()) throw InvalidInput("row " + std::to_string(r) + " is not an array, " + w);
    if (static_cast<Eigen::Index>(row.size()) != cols)
      throw InvalidInput("row " + std::to_string(r) + " has " + std::to_string(row.size()) +
                         " entries, row 0 has " + std::to_string(cols) + ", " + w);
    for (Eigen::Index c = 0; c < cols; ++c)
      m(r, c) = number_from_json(row[static_cast<std::size_t>(c)],
                                 w + "[" + std::to_string(r) + "][" + std::to_string(c) + "]");
  }
  if (cols == 0) return Matrix::Zero(rows, empty_cols == 0 ? 0 : empty_cols);
  return m;
}

Vector vector_from_json(const Json& j, std::string_view where) {
  const std::string w(where);
  if (!j.is_array()) throw InvalidInput("expected an array of numbers, " + w);
  Vector v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) {
    const Json& e = j[i];
    if (e.is_array() && e.size() == 1)
      v(static_cast<Eigen::Index>(i)) = number_from_json(e[0], w + "[" + std::to_string(i) + "]");
    else
      v(static_cast<Eigen::Index>(i)) = number_from_json(e, w + "[" + std::to_string(i) + "]");
  }
  return v;
}

Json number_to_json(double x) {
  if (std::isnan(x)) return nullptr;
  if (std::isinf(x)) return x > 0 ? 1e308 : -1e308;
  return x;
}

Json matrix_to_json(const Eigen::Ref<const Matrix>& m) {
  Json out = Json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    Json row = Json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(number_to_json(m(r, c)));
    out.push_back(std::move(row));
  }
  return out;
}

Json vector_to_json(const Eigen::Ref<const Vector>& v) {
  Json out = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(number_to_json(v(i)));
  return out;
}

Json complex_vector_to_json(const Eigen::Ref<const ComplexVector>& v) {
  Json out = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i)
    out.push_back(Json::array({number_to_json(v(i).real()), number_to_json(v(i).imag())}));
  return out;
}

std::string dump_json(const Json& j, int indent) { return j.dump(indent); }

}  // namespace maglev
