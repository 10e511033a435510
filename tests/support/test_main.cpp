// main() of every test executable but test_worker (which has its own): Boost.Test's runner,
// with the master test suite named after the executable.  The test files define no
// BOOST_TEST_MODULE, so that they share one precompiled header (tests/CMakeLists.txt).
#include <boost/test/unit_test.hpp>

#include <filesystem>

namespace {

bool init() {
  auto& master = boost::unit_test::framework::master_test_suite();
  if (master.argc > 0) master.p_name.value = std::filesystem::path(master.argv[0]).filename().string();
  return true;
}

}  // namespace

int main(int argc, char* argv[]) { return boost::unit_test::unit_test_main(&init, argc, argv); }
