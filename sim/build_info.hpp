#pragma once
// What this wmsim is: its version, the identity of the code that computes a result, and how it
// was built. Generated at every build by cmake/build_info.cmake.

#include <string_view>

namespace wmsim {

struct BuildInfo {
  std::string_view version;   ///< CMake's project(VERSION), e.g. "0.1.0"
  std::string_view build_id;  ///< SHA-256 (hex) of every source and build file that can change a run's result
  std::string_view
      git_commit;  ///< short commit of the checkout it was built from ("-dirty" when modified); empty outside git
  std::string_view build_type;  ///< CMAKE_BUILD_TYPE
  std::string_view compiler;    ///< compiler id and version (part of the build id)
  std::string_view libraries;   ///< versions of Box2D, Eigen and ns-3 ("off" when not built in; part of the build id)
  int hashed_files = 0;         ///< how many files the build id covers
};

const BuildInfo& build_info();

}  // namespace wmsim
