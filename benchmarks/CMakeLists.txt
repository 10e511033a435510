# Benchmarks (Google Benchmark): controller loop timing, hosted measurement, simulation
# throughput, growth with n.  See benchmarks/README.md.
add_library(walker_bench_support STATIC bench_support.cpp)
target_link_libraries(walker_bench_support PUBLIC walker_verification)
target_precompile_headers(walker_bench_support REUSE_FROM walker_model)

# walker-bench replaces operator new/delete and interposes malloc (alloc_count.cpp) to
# count allocations; ${CMAKE_DL_LIBS} for dlsym.
add_executable(walker-bench walker_bench.cpp alloc_count.cpp)
target_link_libraries(walker-bench PRIVATE walker_bench_support walker_verification
                      benchmark::benchmark ${CMAKE_DL_LIBS})
target_precompile_headers(walker-bench REUSE_FROM walker_model)

# walker-profile: one hosted run with integrator statistics (force evaluations per step),
# small enough to run under valgrind --tool=callgrind.
add_executable(walker-profile walker_profile.cpp)
target_link_libraries(walker-profile PRIVATE walker_bench_support)
target_precompile_headers(walker-profile REUSE_FROM walker_model)
