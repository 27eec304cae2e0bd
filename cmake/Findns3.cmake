# Finds ns-3 (Debian 12's libns3-dev 3.37) for network.model ns3: its headers and the libraries
# the WiFi co-simulation links, as imported targets ns3::libcore, ns3::libnetwork, ...
#
# A find module rather than ns-3's own package: Debian's ns3Targets.cmake names helper programs
# (/usr/libexec/ns3/*-creator) that libns3-dev does not ship, so find_package(ns3 CONFIG) fails
# on a machine that has the libraries and headers.
#
# Sets ns3_FOUND and ns3_VERSION.
find_path(ns3_INCLUDE_DIR ns3/core-module.h)
set(_ns3_components core network internet mobility propagation wifi stats bridge traffic-control spectrum antenna)
set(_ns3_missing "")
foreach(c IN LISTS _ns3_components)
  find_library(ns3_${c}_LIBRARY NAMES ns3-${c} ns3.37-${c} ns3.37-${c}-default)
  if(NOT ns3_${c}_LIBRARY)
    list(APPEND _ns3_missing ns3-${c})
  endif()
endforeach()
if(ns3_INCLUDE_DIR AND EXISTS ${ns3_INCLUDE_DIR}/ns3/version-defines.h)
  file(STRINGS ${ns3_INCLUDE_DIR}/ns3/version-defines.h _ns3_major REGEX "define NS3_VERSION_MAJOR")
  file(STRINGS ${ns3_INCLUDE_DIR}/ns3/version-defines.h _ns3_minor REGEX "define NS3_VERSION_MINOR")
  string(REGEX REPLACE ".*NS3_VERSION_MAJOR ([0-9]+).*" "\\1" _ns3_major "${_ns3_major}")
  string(REGEX REPLACE ".*NS3_VERSION_MINOR ([0-9]+).*" "\\1" _ns3_minor "${_ns3_minor}")
  set(ns3_VERSION "${_ns3_major}.${_ns3_minor}")
endif()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(ns3 REQUIRED_VARS ns3_INCLUDE_DIR ns3_core_LIBRARY ns3_wifi_LIBRARY
  ns3_internet_LIBRARY ns3_mobility_LIBRARY ns3_propagation_LIBRARY ns3_network_LIBRARY VERSION_VAR ns3_VERSION
  REASON_FAILURE_MESSAGE "install libns3-dev (scripts/install-deps.sh), or configure with -DWMSIM_NS3=OFF")
if(ns3_FOUND)
  foreach(c IN LISTS _ns3_components)
    if(ns3_${c}_LIBRARY AND NOT TARGET ns3::lib${c})
      add_library(ns3::lib${c} SHARED IMPORTED)
      set_target_properties(ns3::lib${c} PROPERTIES IMPORTED_LOCATION ${ns3_${c}_LIBRARY}
        INTERFACE_INCLUDE_DIRECTORIES ${ns3_INCLUDE_DIR})
    endif()
  endforeach()
endif()
