# The layers (docs/dev.md, "Layers"): the folders of the tree and, for each, the folders it
# may include besides itself (walker_layer_allows_<folder>).  Two rows are not folders: `simbody`
# (<Simbody.h>, <SimTK...>, <simbody/...>) and `eigen` (<Eigen/...>).  A file belongs to the
# folder whose path is the longest prefix of its own (controller/simbody/host.hpp to
# controller/simbody, verification/checks/x/y.hpp to verification/checks).
# cmake/CheckLayers.cmake checks the tree against it; walker_layer (cmake/WalkerPackage.cmake)
# stages each target's headers from it, leaving out the subfolders that are layers of their own.

# The table, lowest layer first: a folder, then what it may include besides itself.
# verification/ is six stages, each a row that may include the stages before it, never one
# after it (docs/dev.md, "Layout"): the oracle, the simulation, the checks, the suites, the
# report, the runner.
set(walker_verification_stages verification/oracle verification/simulation verification/checks
    verification/suite verification/report verification/runner)
set(walker_layer_libs io core controller system controller/simbody model model/simbody
    ${walker_verification_stages})
set(walker_layer_allows_io "")
set(walker_layer_allows_core io)                                       # pure: no Eigen, no Simbody
set(walker_layer_allows_controller core eigen)                         # pure: no Simbody
set(walker_layer_allows_system core simbody)                           # no law, no morphology
set(walker_layer_allows_controller/simbody core controller system eigen simbody)  # no morphology
set(walker_layer_allows_model io core controller eigen)                # pure: no Simbody
set(walker_layer_allows_model/simbody core controller model system eigen simbody)
set(walker_below_verification io core controller system controller/simbody model model/simbody
    eigen simbody)
set(walker_layer_allows_verification/oracle ${walker_below_verification})  # the truth, first
set(walker_layer_allows_verification/simulation ${walker_below_verification} verification/oracle)
set(walker_layer_allows_verification/checks ${walker_below_verification} verification/oracle
    verification/simulation)
set(walker_layer_allows_verification/suite ${walker_below_verification} verification/oracle
    verification/simulation verification/checks)
set(walker_layer_allows_verification/report ${walker_below_verification} verification/oracle
    verification/simulation verification/checks verification/suite)
set(walker_layer_allows_verification/runner ${walker_below_verification} verification/oracle
    verification/simulation verification/checks verification/suite verification/report)
set(walker_layer_allows_apps ${walker_layer_libs} eigen simbody)
set(walker_layer_allows_tests/support ${walker_layer_libs} eigen simbody)  # what the tests share
set(walker_layer_allows_benchmarks ${walker_layer_libs} apps tests/support eigen simbody)
set(walker_layer_allows_python ${walker_layer_libs} eigen simbody)
set(walker_layer_allows_fuzz ${walker_layer_libs} eigen simbody)
set(walker_layer_allows_examples ${walker_layer_libs} eigen simbody)
set(walker_layer_allows_tests ${walker_layer_libs} apps tests/support eigen simbody)
set(walker_layer_folders ${walker_layer_libs} apps tests/support benchmarks python fuzz examples tests)

