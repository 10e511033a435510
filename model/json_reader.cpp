#include "model/json_reader.hpp"

#include <stdexcept>

namespace walker::json {
namespace {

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

/// Parses JSON text into `out`; a problem that stops the parser is returned.
}  // namespace

std::optional<JsonIssue> parse(const std::string& text, Json& out) {
  try {
    out = Json::parse(text);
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

void throwIfIssues(const ReadLog& log, const std::string& source, const std::string& what) {
  if (log.count() == 0) return;
  std::string msg = source + ": " + std::to_string(log.count()) + " problem(s) in the " + what + ":";
  for (const auto& i : log.issues()) msg += "\n  " + i.str();
  throw std::invalid_argument(msg);
}

}  // namespace walker::json

namespace walker::model {

std::string JsonIssue::str() const {
  return (path.empty() ? "<document>" : path) + ": found " + value + ", expected " + expected;
}

}  // namespace walker::model
