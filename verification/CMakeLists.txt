# Running hosted walkers (trajectory + ledger); checks, trials and reports build on it.
add_library(walker_verification STATIC simulation.cpp)
target_include_directories(walker_verification PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(walker_verification PUBLIC walker_host Threads::Threads)
target_precompile_headers(walker_verification REUSE_FROM walker_model)
target_compile_definitions(walker_verification PUBLIC WALKER_VERSION="${WALKER_GIT_DESCRIBE}")
