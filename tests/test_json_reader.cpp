// Tests of core/json_reader.cpp: the limits every JSON loader shares (input size,
// nesting depth, duplicate keys), the bounded value text of messages, safe names, UTF-8,
// tainting and the listing of problems.
#include <boost/test/unit_test.hpp>

#include <string>
#include <vector>

#include <walker/core/json_reader.hpp>
#include <walker/model/morphology.hpp>

using namespace walker;
using json::Json;

namespace {

/// A value nested `depth` arrays deep, built without recursion.
Json nested(std::size_t depth) {
  Json root = Json::array();
  Json* at = &root;
  for (std::size_t d = 1; d < depth; ++d) {
    at->push_back(Json::array());
    at = &(*at)[0];
  }
  return root;
}

}  // namespace

BOOST_AUTO_TEST_CASE(nesting_is_counted_before_parsing) {
  Json out;
  // Exactly kMaxDepth levels: parsed.
  BOOST_TEST(!json::parse(std::string(64, '[') + std::string(64, ']'), out));
  BOOST_TEST(out.dump() == std::string(64, '[') + std::string(64, ']'));
  // One more: refused with the depth and where the first level too deep opens.
  const auto deep = json::parse(" " + std::string(65, '{') , out);
  BOOST_TEST_REQUIRE(deep.has_value());
  BOOST_TEST(deep->value == "<arrays and objects nested 65 levels deep (level 65 opens at byte 66)>");
  BOOST_TEST(deep->expected == "JSON nested at most 64 levels deep");
  // Brackets inside strings (escaped quotes included) are text, not nesting.
  const std::string brackets = "{\"k\": \"" + std::string(1000, '[') + "\\\"" + std::string(1000, '{') + "\"}";
  BOOST_TEST(!json::parse(brackets, out));
  BOOST_TEST(out["k"].get<std::string>().size() == 2001u);
}

BOOST_AUTO_TEST_CASE(input_size_is_bounded) {
  Json out;
  std::string text = "\"" + std::string(json::kMaxInputBytes - 2, 'x') + "\"";
  BOOST_TEST(!json::parse(text, out));
  text += " ";
  const auto big = json::parse(text, out);
  BOOST_TEST_REQUIRE(big.has_value());
  BOOST_TEST(big->value == "<16777217 bytes of text>");
  BOOST_TEST(big->expected == "at most 16777216 bytes of JSON");
}

// Messages quote at most 80 characters of a value, whatever its size or depth, and
// serialise no more than that (a value 100000 levels deep would overflow the stack).
BOOST_AUTO_TEST_CASE(value_text_is_bounded) {
  BOOST_TEST(json::text(Json::parse(R"({"a":[1,2.5,"x"],"b":null})")) ==
             R"({"a":[1,2.5,"x"],"b":null})");
  const std::string deep = json::text(nested(100000));
  BOOST_TEST(deep == std::string(77, '[') + "...");
  Json wide = Json::array();
  for (int i = 0; i < 1000000; ++i) wide.push_back(i);
  const std::string w = json::text(wide);
  BOOST_TEST(w.size() == 80u);
  BOOST_TEST(w.rfind("[0,1,2,3,", 0) == 0);
  BOOST_TEST(json::text(Json(std::string(10000000, 'y'))) == "\"" + std::string(76, 'y') + "...");
  BOOST_TEST(json::text(Json(std::string("a\nb"))) == "\"a\\nb\"");
}

BOOST_AUTO_TEST_CASE(safe_names) {
  const std::vector<std::string> good{"RR", "trunk_rear", "arachnid-6legs", "P12R.v2", "9",
                                      std::string(64, 'a')};
  for (const std::string& name : good) BOOST_TEST(isSafeName(name), name);
  const std::vector<std::string> bad{"",   "R,R",  "a b",  "_x",           "-x",
                                     ".x", "a/b",  "a'b",  "a\"b",         "a\nb",
                                     "caf\xc3\xa9", std::string(65, 'a'), std::string("a\0b", 3)};
  for (const std::string& name : bad) BOOST_TEST(!isSafeName(name), name);
}

BOOST_AUTO_TEST_CASE(tainting_covers_children_only) {
  json::ReadLog log;
  BOOST_TEST(!log.isTainted("/legs/0"));
  log.report("/legs/1", "x", "y");
  BOOST_TEST(log.isTainted("/legs/1"));
  BOOST_TEST(log.isTainted("/legs/1/femur/mass"));
  BOOST_TEST(!log.isTainted("/legs/10"));
  BOOST_TEST(!log.isTainted("/legs"));
  BOOST_TEST(!log.isTainted(""));
  log.taint("");
  BOOST_TEST(log.isTainted("/anything/at/all"));
}

BOOST_AUTO_TEST_CASE(many_problems_are_counted_but_listed_up_to_a_limit) {
  json::ReadLog log;
  for (int i = 0; i < 1000; ++i) log.report(json::childPath("/a", i), "1", "a string");
  try {
    json::throwIfIssues(log, "f.json", "suite file");
    BOOST_FAIL("no throw");
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    BOOST_TEST(msg.rfind("f.json: 1000 problem(s) in the suite file:\n  /a/0: found 1, expected a string\n", 0) == 0);
    BOOST_TEST(msg.find("/a/49:") != std::string::npos);
    BOOST_TEST(msg.find("/a/50:") == std::string::npos);
    BOOST_TEST(msg.substr(msg.size() - 19) == "\n  ... and 950 more");
  }
}

// nlohmann keeps the last of two equal keys without a word: a file with "mass": 1 and then
// "mass": 501 would mean a 501 kg body.  The reader refuses the second, naming its path.
BOOST_AUTO_TEST_CASE(duplicate_keys_are_refused_with_their_path) {
  Json out;
  auto d =
      json::parse(R"({"bodies":[{"mass":1},{"name":"a"},{"com":[1,2],"mass":1,"mass":501}]})", out);
  BOOST_TEST_REQUIRE(d.has_value());
  BOOST_TEST(d->path == "/bodies/2/mass");
  BOOST_TEST(d->value == "<a second \"mass\">");
  BOOST_TEST(d->expected.find("each key once in an object") == 0u, d->expected);
  BOOST_TEST(out.is_null());  // nothing half-read is handed on
  d = json::parse(R"({"trials": 10, "K_P": 2, "trials": 100000})", out);
  BOOST_TEST_REQUIRE(d.has_value());
  BOOST_TEST(d->str() ==
             "/trials: found <a second \"trials\">, expected each key once in an object "
             "(duplicate key \"trials\"; the file would mean only its last value)");
  // Arrays in arrays, and keys escaped as in a JSON pointer.
  d = json::parse(R"([[{"x":1}],[0,{"x":1,"a/b":{"k":1,"k":2}}]])", out);
  BOOST_TEST_REQUIRE(d.has_value());
  BOOST_TEST(d->path == "/1/1/a~1b/k");
  // The same key in different objects, and an object after a finished one, are fine.
  BOOST_TEST(
      !json::parse(R"({"a":{"k":1},"b":{"k":2},"k":[{"k":1},{"k":2,"j":{"k":3}}],"z":{}})", out));
  BOOST_TEST(out["k"][1]["j"]["k"] == 3);
}

BOOST_AUTO_TEST_CASE(morphology_files_refuse_duplicate_keys) {
  std::string text = model::presetJson("arachnid");
  BOOST_TEST_REQUIRE(model::parseMorphology(text, "ok").walker().legs.size() == 4u);
  const std::string at = "\"mass\": ";
  const std::size_t second = text.find(at, text.find(at) + 1);  // the middle segment's
  BOOST_TEST_REQUIRE(second != std::string::npos);
  text.insert(second, "\"mass\": 501, ");
  try {
    model::parseMorphology(text, "dup.json");
    BOOST_FAIL("accepted a duplicate key");
  } catch (const model::MorphologyError& e) {
    BOOST_TEST_REQUIRE(e.issues().size() == 1u);
    BOOST_TEST(e.issues()[0].path == "/trunk/segments/middle/mass", e.what());
    BOOST_TEST(std::string(e.what()).find("duplicate key \"mass\"") != std::string::npos, e.what());
  }
}

BOOST_AUTO_TEST_CASE(utf8) {
  const std::vector<std::string> good{
      "", "abc", "caf\xc3\xa9", "\xe2\x82\xac", "\xf0\x9f\x98\x80", "\xf4\x8f\xbf\xbf"};
  for (const std::string& s : good) BOOST_TEST(json::isValidUtf8(s), s);
  const std::vector<std::string> bad{"\xff",
                                     "a\xc3",
                                     "\xc0\xaf" /* overlong '/' */,
                                     "\xe0\x80\xaf",
                                     "\xed\xa0\x80" /* a surrogate */,
                                     "\xf4\x90\x80\x80" /* > U+10FFFF */,
                                     "\x80",
                                     "\xc3\x28"};
  for (const std::string& s : bad) BOOST_TEST(!json::isValidUtf8(s), s);
  // Messages quote such text without throwing.
  BOOST_TEST(json::text(std::string("a\xff"
                                    "b")) ==
             "\"a\xef\xbf\xbd"
             "b\"");
}
