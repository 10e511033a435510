# Benchmarks (Google Benchmark): controller loop timing, hosted measurement, simulation
# throughput, growth with n.  See benchmarks/README.md.
add_library(walker_bench_support STATIC bench_support.cpp)
target_link_libraries(walker_bench_support PUBLIC walker_verification)
target_precompile_headers(walker_bench_support REUSE_FROM walker_model)

# walker-bench counts allocations with the tests' walker_alloc_count (replaced operator
# new/delete, interposed malloc).
add_executable(walker-bench walker_bench.cpp)
target_link_libraries(walker-bench PRIVATE walker_bench_support walker_verification
                      walker_alloc_count benchmark::benchmark)
target_precompile_headers(walker-bench REUSE_FROM walker_model)

# walker-profile: one hosted run with integrator statistics (force evaluations per step),
# small enough to run under valgrind --tool=callgrind.
add_executable(walker-profile walker_profile.cpp)
target_link_libraries(walker-profile PRIVATE walker_bench_support)
target_precompile_headers(walker-profile REUSE_FROM walker_model)
