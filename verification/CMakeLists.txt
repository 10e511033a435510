# Running hosted walkers (trajectory + ledger), the checks of docs/theory.md section 5, suites,
# the trial runner and the reports, in six stages (docs/dev.md, "Layout").  The suites under
# suites/ are compiled in.
include(${PROJECT_SOURCE_DIR}/cmake/Embed.cmake)
set(_suites ${CMAKE_CURRENT_BINARY_DIR}/suites_embedded.cpp)
walker_embed_json(${_suites} walker::verify::detail embeddedSuites
                  ${CMAKE_CURRENT_SOURCE_DIR}/suites ci full realistic)

# Six stages, one folder each (docs/dev.md, "Layout"; cmake/Layers.cmake: a stage includes
# only the stages before it), one library.
add_library(walker_verification STATIC
            oracle/reference.cpp oracle/paper_claims.cpp oracle/stability.cpp
            oracle/held_damping.cpp
            simulation/simulation.cpp simulation/recorder.cpp simulation/run_spec.cpp
            simulation/run_reference.cpp simulation/controller_file.cpp simulation/equilibrium.cpp
            checks/checks.cpp checks/check_table.cpp checks/gas.cpp checks/robustness.cpp
            suite/suite.cpp suite/suite_load.cpp suite/suite_jobs.cpp suite/plan.cpp
            suite/trial_row.cpp suite/trial_row_read.cpp suite/stability_study.cpp
            report/junit.cpp report/run_analysis.cpp
            runner/runner.cpp runner/runner_plan.cpp runner/runner_job.cpp runner/runner_worker.cpp
            runner/runner_files.cpp runner/messages.cpp runner/falsify.cpp runner/falsify_search.cpp
            ${_suites})
foreach(stage oracle simulation checks suite report runner)
  walker_layer(walker_verification verification/${stage})
endforeach()
walker_export(walker_verification verification)
target_link_libraries(walker_verification PUBLIC walker_host walker_model walker_io Threads::Threads)
# walker falsify's search (runner/falsify_search.cpp): NLopt's CRS2 and BOBYQA (Debian:
# libnlopt-cxx-dev)
target_link_libraries(walker_verification PRIVATE NLopt::nlopt_cxx)
target_precompile_headers(walker_verification REUSE_FROM walker_model)
# The build's version (runner/version.hpp), in a generated file of its own (rewritten only
# when the version changes, and kept out of the unity batches).
configure_file(runner/version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.cpp @ONLY)
target_sources(walker_verification PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/version.cpp PROPERTIES
                            SKIP_UNITY_BUILD_INCLUSION ON SKIP_PRECOMPILE_HEADERS ON)
# The trajectory CSV's columns (simulation/csv_schema.hpp: the writer's and every reader's).
target_sources(walker_verification PRIVATE simulation/csv_schema.cpp)
# The report, one job a file (report/report_internal.hpp lists them).
target_sources(walker_verification PRIVATE report/report.cpp report/report_merge.cpp
               report/report_summary.cpp report/report_maps.cpp report/report_diagnosis.cpp
               report/report_terminal.cpp report/report_markdown.cpp
               report/report_markdown_tables.cpp report/report_markdown_text.cpp
               report/report_plots.cpp report/report_robustness.cpp)
walker_unity(walker_verification)
