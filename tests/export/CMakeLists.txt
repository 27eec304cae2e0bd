find_package(zstd REQUIRED CONFIG)  # the writer test decompresses the chunks itself
wmsim_test(export_mcap_writer_test mcap_writer_test.cpp LIBS wmsim_export zstd::libzstd_shared)

wmsim_test(export_cli_test export_cli_test.cpp LIBS wmsim_model)
add_dependencies(export_cli_test wmsim)
target_compile_definitions(export_cli_test PRIVATE WMSIM_EXE="$<TARGET_FILE:wmsim>")

# The exported file read by the official TypeScript library (node, tools/mcap-check).
add_test(NAME export/McapCheck.TheReferenceReaderValidatesCrcsSchemasAndCounts
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mcap_check_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/mcap_check_work)
set_tests_properties(export/McapCheck.TheReferenceReaderValidatesCrcsSchemasAndCounts PROPERTIES TIMEOUT 600)
