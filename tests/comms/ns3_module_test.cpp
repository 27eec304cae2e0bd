// The ns-3 module (comms/ns3_module.hpp): a process maps ns-3 only once it loads the module, the
// module is found beside the program or in the build tree, and one that cannot be used is refused
// naming each path tried and why.
#include "comms/ns3_module.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/support/files.hpp"

namespace wmsim::ns3b {
namespace {

namespace fs = std::filesystem;

bool maps_ns3() { return test_support::slurp("/proc/self/maps").find("libns3-core") != std::string::npos; }

// The message load_module refuses `paths` with ("" when it loads one).
std::string refusal(const std::vector<std::string>& paths) {
  try {
    load_module(paths);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(Ns3Module, NothingOfNs3IsMappedUntilTheModuleIsLoaded) {
  EXPECT_FALSE(maps_ns3());
  const Api& api = module();
  EXPECT_EQ(api.version, kApiVersion);
  EXPECT_TRUE(maps_ns3());
  EXPECT_EQ(&module(), &api);  // loaded once
}

TEST(Ns3Module, ItIsLookedForBesideTheProgramThenInTheBuildTree) {
  const std::vector<std::string> paths = module_paths();
  ASSERT_GE(paths.size(), 2u);
  const fs::path program = fs::canonical("/proc/self/exe");
  EXPECT_EQ(paths.front(), (program.parent_path() / "../lib/wmsim/libwmsim_ns3.so").lexically_normal().string());
  EXPECT_EQ(paths.back(), NS3_MODULE);
}

TEST(Ns3Module, AnUnloadablePathIsRefusedNamingItAndWhy) {
  const fs::path d = test_support::fresh_test_dir("comms/ns3_module");
  const std::string missing = (d / "missing/libwmsim_ns3.so").string(), text = (d / "text.so").string();
  std::ofstream(text) << "not a shared object\n";
  const std::string what = refusal({missing, text, STALE_MODULE, OTHER_SOURCES_MODULE});
  EXPECT_NE(what.find("network.model ns3: this wmsim's ns-3 module (libwmsim_ns3.so) could not be loaded"),
            std::string::npos)
      << what;
  EXPECT_NE(what.find(missing + ": cannot open shared object file: No such file or directory"), std::string::npos)
      << what;
  EXPECT_NE(what.find(text + ": "), std::string::npos) << what;  // and dlerror's reason
  EXPECT_NE(what.find(std::string(STALE_MODULE) + ": interface version " + std::to_string(kApiVersion + 1) +
                      ", this wmsim needs " + std::to_string(kApiVersion)),
            std::string::npos)
      << what;
  EXPECT_NE(what.find(std::string(OTHER_SOURCES_MODULE) + ": built from other sources (0000, this wmsim's "),
            std::string::npos)
      << what;
  EXPECT_NE(what.find("cmake --build BUILD --target wmsim_ns3"), std::string::npos) << what;
}

TEST(Ns3Module, TheFirstPathThatLoadsIsTakenAndOneBackendAtATime) {
  const Api& api = load_module({"/nonexistent/libwmsim_ns3.so", NS3_MODULE});
  EXPECT_EQ(&api, &module());
  Config c;
  c.robots = 2;
  std::string error;
  Backend* one = api.create(c, &error);
  ASSERT_NE(one, nullptr) << error;
  EXPECT_EQ(api.create(c, &error), nullptr);
  EXPECT_EQ(error, "ns-3: one simulation at a time per process");
  api.destroy(one);
  Backend* again = api.create(c, &error);
  ASSERT_NE(again, nullptr) << error;
  api.destroy(again);
}

}  // namespace
}  // namespace wmsim::ns3b
