find_package(GTest REQUIRED)
include(GoogleTest)

# wmsim_test(NAME source.cpp... LIBS lib...): one test executable, every case listed in ctest.
function(wmsim_test name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    WMSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" WMSIM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # Cases are listed as layer/Suite.Case, so `ctest -R physics/` selects a folder's tests.
  get_filename_component(layer ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  gtest_discover_tests(${name} TEST_PREFIX "${layer}/" NO_PRETTY_VALUES DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

foreach(layer IN LISTS WMSIM_LAYERS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()

# In the sanitizer build, a Python that imports the module needs the sanitizers' runtimes first
# (CPython itself keeps memory at exit that LeakSanitizer would report): the environment of every
# test that runs one.
set(WMSIM_PYTHON_PRELOAD "")
set(WMSIM_SANITIZER_RUNTIMES "")
if(WMSIM_SANITIZE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE asan OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so OUTPUT_VARIABLE ubsan OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(WMSIM_SANITIZER_RUNTIMES "${asan} ${ubsan}")
  set(WMSIM_PYTHON_PRELOAD "LD_PRELOAD=${WMSIM_SANITIZER_RUNTIMES};ASAN_OPTIONS=detect_leaks=0")
endif()

# `import wmsim` from Python (not a layer of the library, so listed on its own).
add_subdirectory(python)

# Every wmsim command, option example and example error line in the README, run as a reader runs it.
add_test(NAME readme/Readme.EveryCommandOptionAndErrorExampleRunsAsShown
  COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/readme_test.py ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/readme_work ${Python_EXECUTABLE})
# Its Python one-liner preloads the sanitizers' runtimes, if any (README_TEST_PRELOAD).
set_tests_properties(readme/Readme.EveryCommandOptionAndErrorExampleRunsAsShown PROPERTIES TIMEOUT 900
  ENVIRONMENT "README_TEST_PRELOAD=${WMSIM_SANITIZER_RUNTIMES}")

# The layer order of WMSIM_LAYERS, held by every #include of the sources and tests.
add_test(NAME layers/Layers.EveryIncludeFollowsTheLayerOrderAndResolves
  COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layers_test.py ${PROJECT_SOURCE_DIR})
# The public interface's version, held to its headers' code (wmsim/interface.sha256).
add_test(NAME interface/Interface.TheVersionChangesWithThePublicHeaders
  COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/interface_test.py ${PROJECT_SOURCE_DIR})
add_test(NAME interface/Interface.TheCheckFailsOnADeclarationNotOnAComment
  COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/interface_test.py ${PROJECT_SOURCE_DIR} --self-test)
# The documents: docs/thesis.md's sections cited as they exist, links that reach their files.
add_test(NAME docs/Docs.EveryThesisCitationNamesASectionOfDocsThesis
  COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs_test.py ${PROJECT_SOURCE_DIR} citations)
add_test(NAME docs/Docs.EveryRelativeLinkReachesAFile
  COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs_test.py ${PROJECT_SOURCE_DIR} links)
# The layout of every C++ file, as .clang-format says (Debian's clang-format 14).
find_program(WMSIM_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(WMSIM_CLANG_FORMAT)
  add_test(NAME format/Format.EveryCppFileIsLaidOutAsClangFormatSays
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/format_test.sh ${PROJECT_SOURCE_DIR} ${WMSIM_CLANG_FORMAT})
endif()
add_test(NAME docs/Docs.TheCommandReferenceHasEverySynopsisOfWmsimHelp
  COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs_test.py ${PROJECT_SOURCE_DIR} cli $<TARGET_FILE:wmsim>)
add_test(NAME docs/Docs.TheStudyScriptsUnitsAreTheProgramsUnits
  COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs_test.py ${PROJECT_SOURCE_DIR} units)
