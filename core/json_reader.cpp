#include <walker/core/json_reader.hpp>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <walker/io/files.hpp>

namespace walker::json {
namespace {

/// Appends `j` as dump() prints it, stopping soon after `out` reaches `limit` characters.
/// The recursion is as deep as the nesting shown, which is less than `limit`.
void appendText(const Json& j, std::string& out, std::size_t limit) {
  if (out.size() > limit) return;
  auto dumpScalar = [](const Json& v) {
    return v.dump(-1, ' ', false, Json::error_handler_t::replace);
  };
  if (j.is_object()) {
    out += '{';
    bool first = true;
    for (const auto& item : j.items()) {
      if (out.size() > limit) return;
      if (!first) out += ',';
      first = false;
      out += dumpScalar(Json(item.key().substr(0, limit + 1)));
      out += ':';
      appendText(item.value(), out, limit);
    }
    out += '}';
  } else if (j.is_array()) {
    out += '[';
    bool first = true;
    for (const Json& v : j) {
      if (out.size() > limit) return;
      if (!first) out += ',';
      first = false;
      appendText(v, out, limit);
    }
    out += ']';
  } else if (j.is_string()) {
    // Only the start of a long string is shown: it is cut before it is quoted.
    const std::string& s = j.get_ref<const std::string&>();
    out += dumpScalar(Json(s.size() > limit + 1 ? s.substr(0, limit + 1) : s));
  } else {
    out += dumpScalar(j);
  }
}

/// The deepest nesting of arrays and objects in JSON text, found without parsing it
/// (brackets inside strings do not count), and the byte (1-based) at which the first
/// container deeper than kMaxDepth opens (0 when none does).  On text that is not JSON it
/// still bounds the depth the parser reaches before it stops at the first error.
std::pair<std::size_t, std::size_t> nesting(const std::string& text) {
  std::size_t depth = 0, deepest = 0, first_too_deep = 0;
  bool in_string = false, escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
      if (depth == kMaxDepth + 1 && first_too_deep == 0) first_too_deep = i + 1;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return {deepest, first_too_deep};
}

/// Follows the JSON path of the value being parsed, for a problem that stops the
/// parser: nlohmann refuses a number that overflows a double ("1e999") without saying
/// where it is.
class PathTracker : public nlohmann::json_sax<Json> {
 public:
  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override {
    value();
    frames_.push_back({false, 0, ""});
    return true;
  }
  bool key(string_t& k) override {
    frames_.back().key = k;
    return true;
  }
  bool end_object() override { return end(); }
  bool start_array(std::size_t) override {
    value();
    frames_.push_back({true, 0, ""});
    return true;
  }
  bool end_array() override { return end(); }
  bool parse_error(std::size_t, const std::string& token, const Json::exception&) override {
    // The value being parsed when the parser stopped: the next element of an array,
    // or the value of the last key of an object.
    token_ = token;
    path_.clear();
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      const Frame& f = frames_[i];
      // An enclosing array's current element is the container being parsed (already
      // counted); the innermost array's is the next one (not yet counted).
      const bool innermost = i + 1 == frames_.size();
      path_ =
          f.array ? childPath(path_, innermost ? f.count : f.count - 1) : childPath(path_, f.key);
    }
    return false;
  }
  const std::string& errorPath() const { return path_; }
  const std::string& errorToken() const { return token_; }

 private:
  struct Frame {
    bool array;
    std::size_t count;  ///< array elements started so far
    std::string key;    ///< last object key
  };
  bool value() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().count;
    return true;
  }
  bool end() {
    frames_.pop_back();
    return true;
  }
  std::vector<Frame> frames_;
  std::string path_, token_;
};

}  // namespace

void DuplicateKeys::event(Json::parse_event_t e, const Json& parsed) {
  using E = Json::parse_event_t;
  switch (e) {
    case E::object_start:
    case E::array_start:
    case E::value:
      if (!frames_.empty() && frames_.back().array) ++frames_.back().count;
      if (e != E::value) frames_.push_back({e == E::array_start, 0, "", {}});
      break;
    case E::object_end:
    case E::array_end:
      if (!frames_.empty()) frames_.pop_back();
      break;
    case E::key: {
      if (frames_.empty() || frames_.back().array) break;
      Frame& f = frames_.back();
      f.key = parsed.is_string() ? parsed.get<std::string>() : std::string();
      if (f.keys.insert(f.key).second || first_) break;
      // The path of the object (each enclosing array's current element, each enclosing
      // object's current key), then the key.
      std::string path;
      for (std::size_t i = 0; i + 1 < frames_.size(); ++i)
        path = frames_[i].array ? childPath(path, frames_[i].count - 1)
                                : childPath(path, frames_[i].key);
      first_ = JsonIssue{childPath(path, f.key), "<a second " + text(f.key) + ">",
                         "each key once in an object (duplicate key " + text(f.key) +
                             "; the file would mean only its last value)"};
      break;
    }
  }
}

std::string bound(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

std::string Range::expected() const {
  const std::string tail = *note ? std::string(" (") + note + ")" : std::string();
  if (std::isinf(hi)) return std::string("a number ") + (lo_inclusive ? ">= " : "> ") + bound(lo) + tail;
  return "a number in " + std::string(lo_inclusive ? "[" : "(") + bound(lo) + ", " + bound(hi) + "]" + tail;
}

bool checkNumber(ReadLog& log, const std::string& path, double x, const Range& range) {
  if (!std::isfinite(x)) {
    log.report(path, text(x), "a finite number");
    return false;
  }
  if (range.contains(x)) return true;
  log.report(path, text(x), range.expected());
  return false;
}

std::string text(const Json& j) {
  std::string s;
  appendText(j, s, kMaxValueText);
  if (s.size() > kMaxValueText) s = s.substr(0, kMaxValueText - 3) + "...";
  return s;
}

std::optional<JsonIssue> parse(const std::string& text, Json& out) {
  if (text.size() > kMaxInputBytes)
    return JsonIssue{"", "<" + std::to_string(text.size()) + " bytes of text>",
                     "at most " + std::to_string(kMaxInputBytes) + " bytes of JSON"};
  if (const auto [deepest, at] = nesting(text); deepest > kMaxDepth)
    return JsonIssue{"",
                     "<arrays and objects nested " + std::to_string(deepest) +
                         " levels deep (level " + std::to_string(kMaxDepth + 1) +
                         " opens at byte " + std::to_string(at) + ")>",
                     "JSON nested at most " + std::to_string(kMaxDepth) + " levels deep"};
  try {
    DuplicateKeys duplicates;
    out = Json::parse(text, [&duplicates](int, Json::parse_event_t e, Json& parsed) {
      duplicates.event(e, parsed);
      return true;
    });
    if (duplicates.first()) {
      out = Json();
      return duplicates.first();
    }
    return std::nullopt;
  } catch (const Json::parse_error& e) {
    std::string message = e.what();  // "[json.exception.parse_error.101] parse error at ..."
    if (auto end = message.find("] ");
        message.rfind("[json.exception.", 0) == 0 && end != std::string::npos)
      message.erase(0, end + 2);
    return JsonIssue{"", "<syntax error at byte " + std::to_string(e.byte) + ">",
                           "valid JSON (" + message + ")"};
  } catch (const Json::out_of_range&) {
    // A number too large for a double.  Parse again, following the path, to say where.
    PathTracker tracker;
    Json::sax_parse(text, &tracker);
    return JsonIssue{tracker.errorPath(), tracker.errorToken(),
                           "a finite number (this one overflows a double)"};
  }
}

std::optional<JsonIssue> readFile(const std::string& path, const std::string& expected,
                                  std::string& out) {
  try {
    out = io::readRegularFile(path, kMaxInputBytes);
    return std::nullopt;
  } catch (const io::ReadError& e) {
    if (e.kind() == io::ReadError::Kind::too_large)
      return JsonIssue{"", "<a file of " + std::to_string(e.size()) + " bytes>",
                       "a file of at most " + std::to_string(kMaxInputBytes) + " bytes"};
    return JsonIssue{"", "<cannot read the file: " + e.why() + ">", expected};
  }
}

std::string describeIssues(const std::vector<JsonIssue>& issues, const std::string& what) {
  std::string msg =
      std::to_string(issues.size()) + " problem(s)" + (what.empty() ? "" : " in the " + what) + ":";
  for (std::size_t i = 0; i < issues.size() && i < kMaxListedIssues; ++i)
    msg += "\n  " + issues[i].str();
  if (issues.size() > kMaxListedIssues)
    msg += "\n  ... and " + std::to_string(issues.size() - kMaxListedIssues) + " more";
  return msg;
}

void throwIfIssues(const ReadLog& log, const std::string& source, const std::string& what) {
  if (log.count() == 0) return;
  throw std::invalid_argument(source + ": " + describeIssues(log.issues(), what));
}

namespace {

/// The length of the valid UTF-8 sequence starting at s[i], or 0 when none does.
std::size_t utf8Sequence(const std::string& s, std::size_t i) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const unsigned c = p[i];
  std::size_t len;
  unsigned cp;
  if (c < 0x80) return 1;
  if ((c & 0xE0) == 0xC0)
    len = 2, cp = c & 0x1F;
  else if ((c & 0xF0) == 0xE0)
    len = 3, cp = c & 0x0F;
  else if ((c & 0xF8) == 0xF0)
    len = 4, cp = c & 0x07;
  else
    return 0;
  if (i + len > s.size()) return 0;
  for (std::size_t k = 1; k < len; ++k) {
    if ((p[i + k] & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (p[i + k] & 0x3F);
  }
  static constexpr unsigned kMin[5] = {0, 0, 0x80, 0x800, 0x10000};
  if (cp < kMin[len] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
  return len;
}

}  // namespace

bool isValidUtf8(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t len = utf8Sequence(s, i);
    if (len == 0) return false;
    i += len;
  }
  return true;
}

std::string replaceInvalidUtf8(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t len = utf8Sequence(s, i);
    if (len == 0) {
      out += "\xEF\xBF\xBD";  // U+FFFD, the replacement character
      ++i;
    } else {
      out.append(s, i, len);
      i += len;
    }
  }
  return out;
}

}  // namespace walker::json

namespace walker {

std::string JsonIssue::str() const {
  return (path.empty() ? "<document>" : path) + ": found " + value + ", expected " + expected;
}

}  // namespace walker
