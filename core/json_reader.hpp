// A strict JSON reader shared by the morphology, controller-file and suite loaders: every
// problem is collected (not just the first) with its JSON-pointer path, the value found
// and what was expected; unknown keys are errors; a path with a problem taints its
// children so that a missing value is reported once.
//
// Input is bounded before it is parsed: a file must be a regular file of at most
// kMaxInputBytes, and arrays and objects may nest at most kMaxDepth levels deep, so that
// no recursive walk of a parsed value (dumping, copying, comparing) can overflow the
// stack.  Values quoted in messages are abbreviated without serialising them whole.  A key
// given twice in one object is refused (nlohmann would keep the last value silently).
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <climits>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <walker/core/json_issue.hpp>
#include <walker/core/safe_name.hpp>

namespace walker::json {

using Json = nlohmann::ordered_json;
using walker::JsonIssue;
using Vec3 = std::array<double, 3>;  ///< model::Vec3

constexpr std::size_t kMaxValueText = 80;  ///< longer JSON values are abbreviated
/// The largest JSON input accepted [bytes]: 16 MiB, a thousand times a preset or a suite.
constexpr std::size_t kMaxInputBytes = std::size_t(16) << 20;
/// The deepest nesting of arrays and objects accepted; the files here need 5.
constexpr std::size_t kMaxDepth = 64;
/// At most this many problems are listed in a message (the count says how many in all).
constexpr std::size_t kMaxListedIssues = 50;

/// `parent` + "/" + `key`, with the key escaped as in a JSON pointer (RFC 6901).
inline std::string childPath(const std::string& parent, const std::string& key) {
  std::string escaped;
  for (char c : key) {
    if (c == '~')
      escaped += "~0";
    else if (c == '/')
      escaped += "~1";
    else
      escaped += c;
  }
  return parent + "/" + escaped;
}
inline std::string childPath(const std::string& parent, std::size_t index) {
  return parent + "/" + std::to_string(index);
}

/// True when `ancestor` is `path` or one of its parents ("" is everyone's parent).
inline bool isAtOrBelow(const std::string& path, const std::string& ancestor) {
  return path.compare(0, ancestor.size(), ancestor) == 0 &&
         (path.size() == ancestor.size() || path[ancestor.size()] == '/');
}

/// A JSON value as text for a message, abbreviated when long (as dump() would print it,
/// cut at kMaxValueText characters).  Only the part that is shown is serialised, so a
/// huge or deeply nested value costs no more than a short one.
std::string text(const Json& j);
/// A number as JSON text; JSON has no NaN or infinity, so those are spelt out.
inline std::string text(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return Json(x).dump();
}
/// Whether `s` is valid UTF-8 (shortest forms only, no surrogates, at most U+10FFFF).
bool isValidUtf8(const std::string& s);
/// `s` with each byte that is not part of valid UTF-8 replaced by U+FFFD.
std::string replaceInvalidUtf8(const std::string& s);
/// A string as JSON text; invalid UTF-8 bytes are shown as U+FFFD (the message never throws).
inline std::string text(const std::string& s) {
  return Json(isValidUtf8(s) ? s : replaceInvalidUtf8(s)).dump();
}
/// A bound for a message, in 6 significant digits: 10, 0.0001, 1e+06, 6.28319.
std::string bound(double x);
inline std::string text(const char* s) { return text(std::string(s)); }

/// The issues found while reading, and the paths they taint.
class ReadLog {
 public:
  void report(std::string path, std::string value, std::string expected) {
    taint(path);
    issues_.push_back({std::move(path), std::move(value), std::move(expected)});
  }
  /// Marks a path as unusable without reporting (its problem is reported elsewhere).
  void taint(const std::string& path) { tainted_.insert(path); }
  /// True when `path` is at or below a tainted path (looks up `path` and each of its
  /// parents: the cost does not grow with the number of problems).
  bool isTainted(const std::string& path) const {
    if (tainted_.empty()) return false;
    if (tainted_.count("") || tainted_.count(path)) return true;
    for (std::size_t i = path.find('/', 1); i != std::string::npos; i = path.find('/', i + 1))
      if (tainted_.count(path.substr(0, i))) return true;
    return false;
  }
  std::size_t count() const { return issues_.size(); }
  std::vector<JsonIssue>& issues() { return issues_; }
  const std::vector<JsonIssue>& issues() const { return issues_; }

 private:
  std::vector<JsonIssue> issues_;
  std::set<std::string> tainted_;
};

/// The range one number must lie in, and how a message states it: [lo, hi], or (lo, hi]
/// when lo_inclusive is false; hi may be infinite.  `note` (the unit and, where it helps,
/// why) follows the range in messages.  The one range of every reader: the model files',
/// the suites' and the controller files'.
struct Range {
  double lo = 0, hi = std::numeric_limits<double>::infinity();
  bool lo_inclusive = true;
  const char* note = "";
  /// Whether x lies in the range (never for NaN).
  bool contains(double x) const { return (lo_inclusive ? x >= lo : x > lo) && x <= hi; }
  /// "a number in (0, 1000] (rad/s)"; with no upper bound "a number > 0" (">= 0").
  std::string expected() const;
};
/// Reports x at `path` unless it is finite ("a finite number") and in `range`
/// (range.expected()); returns whether it is.
bool checkNumber(ReadLog& log, const std::string& path, double x, const Range& range);

/// Reads a number; reports a wrong type.  Range checks are semantic (stage 2).
inline void readNumber(const Json& j, const std::string& path, ReadLog& log, double& out) {
  if (j.is_number())
    out = j.get<double>();
  else
    log.report(path, text(j), "a number");
}

/// Reads an array of `N` numbers; any problem inside taints the whole array.
template <std::size_t N>
void readNumbers(const Json& j, const std::string& path, ReadLog& log, const char* expected,
                 std::array<double*, N> out) {
  if (!j.is_array() || j.size() != N) {
    log.report(path, text(j), expected);
    return;
  }
  const std::size_t before = log.count();
  for (std::size_t i = 0; i < N; ++i) readNumber(j[i], childPath(path, i), log, *out[i]);
  if (log.count() != before) log.taint(path);
}

/// Reads one JSON object: reports missing and mistyped keys as they are asked for, and
/// (in finish(), at the latest on destruction) every key that was never asked for.  A
/// reader for a missing or non-object value reads nothing and reports nothing more.
class ObjectReader {
 public:
  /// `j` is null when the object is absent (already reported by the caller).
  ObjectReader(const Json* j, std::string path, ReadLog& log)
      : j_(j), path_(std::move(path)), log_(log) {
    if (j_ && !j_->is_object()) {
      log_.report(path_, text(*j_), "an object");
      j_ = nullptr;
    }
  }
  ObjectReader(ObjectReader&& o) noexcept
      : j_(o.j_), path_(std::move(o.path_)), log_(o.log_), seen_(std::move(o.seen_)) {
    o.j_ = nullptr;
  }
  ObjectReader(const ObjectReader&) = delete;
  ObjectReader& operator=(const ObjectReader&) = delete;
  ObjectReader& operator=(ObjectReader&&) = delete;
  ~ObjectReader() { finish(); }

  const std::string& path() const { return path_; }
  std::string path(const std::string& key) const { return childPath(path_, key); }
  ReadLog& log() const { return log_; }

  /// Whether `key` is present (for optional keys; marks it as known).
  bool has(const std::string& key) {
    if (!j_) return false;
    seen_.insert(key);
    return j_->contains(key);
  }

  /// The value of `key`, or null (reported as missing, described by `expected`).
  const Json* get(const std::string& key, const char* expected) {
    if (!j_) return nullptr;
    seen_.insert(key);
    auto it = j_->find(key);
    if (it == j_->end()) {
      log_.report(path(key), "<missing>", expected);
      return nullptr;
    }
    return &*it;
  }

  void number(const std::string& key, double& out) {
    if (const Json* v = get(key, "a number")) readNumber(*v, path(key), log_, out);
  }
  void integer(const std::string& key, int& out) {
    const Json* v = get(key, "an integer");
    if (!v) return;
    bool fits = false;  // nlohmann holds non-negative integers as unsigned
    if (v->is_number_unsigned())
      fits = v->get<unsigned long long>() <= INT_MAX;
    else if (v->is_number_integer())
      fits = v->get<long long>() >= INT_MIN;
    if (fits)
      out = v->get<int>();
    else
      log_.report(path(key), text(*v), "an integer");
  }
  void string(const std::string& key, std::string& out) {
    const Json* v = get(key, "a string");
    if (!v) return;
    if (v->is_string())
      out = v->get<std::string>();
    else
      log_.report(path(key), text(*v), "a string");
  }
  void vec3(const std::string& key, Vec3& out) {
    constexpr const char* expected = "an array of 3 numbers";
    if (const Json* v = get(key, expected))
      readNumbers<3>(*v, path(key), log_, expected, {&out[0], &out[1], &out[2]});
  }
  void limits(const std::string& key, double& lower, double& upper) {
    constexpr const char* expected = "an array of 2 numbers [lower, upper]";
    if (const Json* v = get(key, expected))
      readNumbers<2>(*v, path(key), log_, expected, {&lower, &upper});
  }
  /// A reader for the sub-object at `key` (a dead one when missing).
  ObjectReader object(const std::string& key) {
    return ObjectReader(get(key, "an object"), path(key), log_);
  }

  /// An array value, or null (missing or not an array: reported).
  const Json* array(const std::string& key, const char* expected) {
    const Json* v = get(key, expected);
    if (v && !v->is_array()) {
      log_.report(path(key), text(*v), expected);
      return nullptr;
    }
    return v;
  }

  /// Reports the keys never asked for.  Idempotent.
  void finish() {
    if (!j_) return;
    std::string known;
    for (const auto& k : seen_) known += (known.empty() ? "" : ", ") + k;
    for (const auto& item : j_->items())
      if (!seen_.count(item.key()))
        log_.report(path(item.key()), text(item.value()),
                    "no such key (known here: " + known + ")");
    j_ = nullptr;
  }

 private:
  const Json* j_;
  std::string path_;
  ReadLog& log_;
  std::set<std::string> seen_;
};

/// Finds keys given twice in one object while nlohmann's parser runs: feed it every event
/// of Json::parse's parser callback.  first() is the first repeated key, named by its JSON
/// path (e.g. "/bodies/2/mass", value "<a second \"mass\">").
class DuplicateKeys {
 public:
  void event(Json::parse_event_t e, const Json& parsed);
  const std::optional<JsonIssue>& first() const { return first_; }

 private:
  struct Frame {
    bool array;
    std::size_t count;           ///< array elements started so far
    std::string key;             ///< last object key
    std::set<std::string> keys;  ///< an object's keys so far
  };
  std::vector<Frame> frames_;
  std::optional<JsonIssue> first_;
};

/// Parses JSON text into `out`; a problem that stops the parser is returned: text longer
/// than kMaxInputBytes, nesting deeper than kMaxDepth (both checked before parsing), a
/// syntax error with its byte, a number overflowing a double with its path, or the first
/// key repeated in an object with its path.
std::optional<JsonIssue> parse(const std::string& text, Json& out);

/// Reads the JSON input file at `path` into `out` (a regular file of at most
/// kMaxInputBytes: see io::readRegularFile).  A problem is returned as an issue of the
/// document: the value "<cannot read the file: WHY>" and `expected` (e.g. "a readable
/// morphology JSON file"), or the value "<a file of N bytes>" for one too large.
std::optional<JsonIssue> readFile(const std::string& path, const std::string& expected,
                                  std::string& out);

/// "N problem(s) in the <what>:" (or "N problem(s):" when `what` is empty) and one line
/// per issue, at most kMaxListedIssues of them and then "... and K more".
std::string describeIssues(const std::vector<JsonIssue>& issues, const std::string& what);

/// Throws std::invalid_argument "<source>: " + describeIssues(log's issues, what);
/// returns when there are none.
void throwIfIssues(const ReadLog& log, const std::string& source, const std::string& what);

}  // namespace walker::json
