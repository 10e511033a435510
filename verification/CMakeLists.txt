# Running hosted walkers (trajectory + ledger), the checks of docs/theory.md section 5, suites,
# the trial runner and the reports.  The suites under suites/ are compiled in.
include(${PROJECT_SOURCE_DIR}/cmake/Embed.cmake)
set(_suites ${CMAKE_CURRENT_BINARY_DIR}/suites_embedded.cpp)
walker_embed_json(${_suites} walker::verify::detail embeddedSuites
                  ${CMAKE_CURRENT_SOURCE_DIR}/suites ci full realistic)

add_library(walker_verification STATIC simulation.cpp recorder.cpp reference.cpp paper_claims.cpp checks.cpp gas.cpp
            trial_row.cpp plan.cpp messages.cpp junit.cpp suite.cpp runner.cpp
            controller_file.cpp run_spec.cpp run_analysis.cpp run_reference.cpp equilibrium.cpp
            stability.cpp stability_study.cpp held_damping.cpp robustness.cpp falsify.cpp
            falsify_search.cpp
            ${_suites})
walker_layer(walker_verification verification)
walker_export(walker_verification verification)
target_link_libraries(walker_verification PUBLIC walker_host walker_model walker_io Threads::Threads)
# walker falsify's search (falsify_search.cpp): NLopt's CRS2 and BOBYQA (Debian: libnlopt-cxx-dev)
target_link_libraries(walker_verification PRIVATE NLopt::nlopt_cxx)
target_precompile_headers(walker_verification REUSE_FROM walker_model)
target_compile_definitions(walker_verification PUBLIC WALKER_VERSION="${WALKER_GIT_DESCRIBE}")
# The trajectory CSV's columns (csv_schema.hpp: the writer's and every reader's).
target_sources(walker_verification PRIVATE csv_schema.cpp)
# The report, one job a file (report_internal.hpp lists them).
target_sources(walker_verification PRIVATE report.cpp report_merge.cpp report_summary.cpp
               report_markdown.cpp report_plots.cpp report_robustness.cpp)
