// Tests of verification/simulation/controller_file.cpp: gains and law (36) parameters read from
// JSON, with every range error named by the file and the JSON path.
#include <boost/test/unit_test.hpp>

#include <unistd.h>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include <walker/verification/simulation/controller_file.hpp>

using namespace walker;
namespace fs = std::filesystem;

namespace {

constexpr int kJoints = 14;

std::string errorOf(const std::string& text) {
  try {
    verify::parseControllerFile(text, kJoints, "gains.json");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  BOOST_FAIL("accepted " << text);
  return "";
}

const std::string kHeader = "gains.json: 1 problem(s) in the controller file:\n  ";

}  // namespace

BOOST_AUTO_TEST_CASE(reads_numbers_and_arrays) {
  const verify::ControllerFile cf = verify::parseControllerFile(
      R"({"gains": {"K_P": 8, "K_D": [0.1,0.1,0.1,0.1,0.1,0.1,0.1,0.1,0.1,0.1,0.1,0.1,0.1,0.2]},
          "law36": {"kappa_min": 0.5}})",
      kJoints, "gains.json");
  BOOST_TEST(cf.gains.K_P.size() == kJoints);
  BOOST_TEST(cf.gains.K_P[13] == 8.0);
  BOOST_TEST(cf.gains.K_D[13] == 0.2);
  BOOST_TEST(cf.gains.K_j[0] == 1e-3);  // a default
  BOOST_TEST(cf.law36.kappa_min == 0.5);
  BOOST_TEST(cf.law36.kappa_rate_max == 50.0);
  const std::string configs = std::string(WALKER_SOURCE_DIR) + "/controller/configs/";
  BOOST_TEST(verify::loadControllerFile(configs + "walking.json", kJoints).gains.K_P[0] == 8.0);
  const verify::ControllerFile down = verify::loadControllerFile(configs + "walking-feet-down.json", kJoints);
  BOOST_TEST(down.gains.K_P[0] == 96.0);
  BOOST_TEST(down.gains.K_D[13] == 0.4);
}

BOOST_AUTO_TEST_CASE(range_errors_name_the_file_and_the_path) {
  std::string kp = R"({"gains": {"K_P": [-2)";
  for (int i = 1; i < kJoints; ++i) kp += ",2";
  kp += "]}}";
  BOOST_TEST(errorOf(kp) == kHeader + "/gains/K_P/0: found -2.0, expected a number in (0, 10000] (N m/rad)");
  BOOST_TEST(errorOf(R"({"gains": {"K_D": 0}})") ==
             kHeader + "/gains/K_D: found 0.0, expected a number in (0, 1000] (N m s/rad)");
  BOOST_TEST(errorOf(R"({"gains": {"K_P": 1e308}})") ==
             kHeader + "/gains/K_P: found 1e+308, expected a number in (0, 10000] (N m/rad)");
  BOOST_TEST(errorOf(R"({"gains": {"K_c": [0, -1, 0]}})") ==
             kHeader + "/gains/K_c/1: found -1.0, expected a number in [0, 1000] (W s^2/m^2)");
  BOOST_TEST(errorOf(R"({"gains": {"K_F": [1, 2]}})") ==
             kHeader + "/gains/K_F: found [1,2], expected a number or an array of 6 numbers");
  BOOST_TEST(errorOf(R"({"law36": {"kappa_min": 2}})") ==
             kHeader + "/law36/kappa_min: found 2.0, expected a number in (0, 1] (the smallest stiffness scale kappa)");
  BOOST_TEST(errorOf(R"({"law36": {"kappa_rise_max": -1}})") ==
             kHeader + "/law36/kappa_rise_max: found -1.0, expected a number in (0, 1e+06] (1/s)");
  BOOST_TEST(errorOf(R"({"gains": {"KP": 2}})").find("/gains/KP: found 2, expected no such key") !=
             std::string::npos);
}

BOOST_AUTO_TEST_CASE(only_regular_json_files_are_read) {
  const fs::path fifo = fs::temp_directory_path() / ("walker_test_controller_fifo_" + std::to_string(::getpid()));
  fs::remove(fifo);
  BOOST_REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  for (const std::string& path : {fifo.string(), std::string(WALKER_SOURCE_DIR), std::string("/dev/zero")}) {
    BOOST_TEST_CONTEXT(path) {
      try {
        verify::loadControllerFile(path, kJoints);
        BOOST_FAIL("loaded " << path);
      } catch (const std::invalid_argument& e) {
        const std::string msg = e.what();
        BOOST_TEST(msg.rfind(path + ": 1 problem(s) in the controller file:\n  <document>: found "
                                    "<cannot read the file: it is ", 0) == 0, msg);
        BOOST_TEST(msg.find("not a regular file>, expected a readable controller JSON file") !=
                   std::string::npos, msg);
      }
    }
  }
  fs::remove(fifo);
  BOOST_TEST(errorOf(std::string(70, '[') + std::string(70, ']')).find("nested 70 levels deep") !=
             std::string::npos);
}

// A second K_P would silently win (nlohmann keeps the last): refused, naming its path.
BOOST_AUTO_TEST_CASE(duplicate_keys_are_refused) {
  const std::string msg = errorOf(R"({"gains": {"K_P": 2, "K_D": 0.1, "K_P": 9999}})");
  BOOST_TEST(msg == kHeader +
                        "/gains/K_P: found <a second \"K_P\">, expected each key once in an "
                        "object (duplicate key \"K_P\"; the file would mean only its last value)",
             msg);
}
