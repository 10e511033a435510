# Benchmarks (Google Benchmark): controller loop timing, hosted measurement, simulation
# throughput, growth with n.  See benchmarks/README.md.
add_library(walker_bench_support STATIC bench_support.cpp)
walker_layer(walker_bench_support benchmarks)
target_link_libraries(walker_bench_support PUBLIC walker_verification)
target_precompile_headers(walker_bench_support REUSE_FROM walker_model)

# walker-bench counts allocations with the tests' walker_alloc_count (replaced operator
# new/delete, interposed malloc).
# The work-precision study (walker-bench --work-precision; walker-mujoco-bench).
add_library(walker_work_precision STATIC work_precision.cpp)
target_link_libraries(walker_work_precision PUBLIC walker_bench_support)
target_precompile_headers(walker_work_precision REUSE_FROM walker_model)

add_executable(walker-bench walker_bench.cpp bench_micro.cpp bench_sim.cpp bench_summary.cpp)
target_link_libraries(walker-bench PRIVATE walker_work_precision walker_bench_support walker_verification
                      walker_alloc_count benchmark::benchmark)
target_precompile_headers(walker-bench REUSE_FROM walker_model)

# walker-profile: one hosted run with integrator statistics (force evaluations per step),
# small enough to run under valgrind --tool=callgrind.
add_executable(walker-profile walker_profile.cpp)
target_link_libraries(walker-profile PRIVATE walker_bench_support)
target_precompile_headers(walker-profile REUSE_FROM walker_model)

# walker-mujoco-bench: the work-precision study with MuJoCo in the same rounds (the
# project's URDF export with a free joint and a floor, the same pure law), built when
# Debian's libmujoco-dev (2.2.2) is installed.
find_path(WALKER_MUJOCO_INCLUDE mujoco/mujoco.h)
find_library(WALKER_MUJOCO_LIBRARY mujoco)
if(WALKER_MUJOCO_INCLUDE AND WALKER_MUJOCO_LIBRARY)
  add_executable(walker-mujoco-bench mujoco_walker.cpp)
  target_include_directories(walker-mujoco-bench PRIVATE ${WALKER_MUJOCO_INCLUDE})
  target_link_libraries(walker-mujoco-bench PRIVATE walker_work_precision ${WALKER_MUJOCO_LIBRARY})
  target_precompile_headers(walker-mujoco-bench REUSE_FROM walker_model)
  message(STATUS "walker-mujoco-bench: MuJoCo found (${WALKER_MUJOCO_LIBRARY})")
else()
  message(STATUS "walker-mujoco-bench: not built (no libmujoco-dev)")
endif()
