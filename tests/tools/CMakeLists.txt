# End-to-end tests of the command-line tools: exit codes, messages, outputs.
pack_add_test(test_voro_analyze_cli SOURCES test_voro_analyze_cli.cpp LIBS pack_cli_helpers pack_core)
add_dependencies(test_voro_analyze_cli voro-analyze)
pack_add_test(test_dem_pack_cli SOURCES test_dem_pack_cli.cpp LIBS pack_cli_helpers pack_core)
add_dependencies(test_dem_pack_cli dem-pack voro-analyze)
# The campaign workflow (tools/campaign) end to end on its tiny grid through snakemake:
# about a minute on 2 cores. Skipped (exit 77) when snakemake is not installed.
# (Python 3 standard library only: the interpreter of src/python when it is built.)
if(Python3_EXECUTABLE)
  set(PACK_CAMPAIGN_PYTHON ${Python3_EXECUTABLE})
else()
  find_program(PACK_CAMPAIGN_PYTHON python3 REQUIRED)
endif()
add_test(NAME campaign.tiny_grid
         COMMAND ${PACK_CAMPAIGN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_campaign.py
                 --bin ${CMAKE_BINARY_DIR}/bin --source ${CMAKE_SOURCE_DIR})
set_tests_properties(campaign.tiny_grid PROPERTIES LABELS "campaign" TIMEOUT 400 SKIP_RETURN_CODE 77)
# The report's statistics: the pooled seed error and the shape of P_>(omega_s), known answers
# on closed forms, analytic curves and synthetic campaigns
# (standard library only; a second).
add_test(NAME campaign.report_statistics
         COMMAND ${PACK_CAMPAIGN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_campaign_report.py
                 --source ${CMAKE_SOURCE_DIR})
set_tests_properties(campaign.report_statistics PROPERTIES LABELS "unit" TIMEOUT 60)
