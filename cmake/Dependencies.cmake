# Third-party libraries, all from Debian packages (cmake/install-deps.sh installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)       # fixed-size linear algebra in the GNC library
find_package(GTest REQUIRED)                      # unit and paper-reproduction tests
find_package(benchmark REQUIRED)                  # Google Benchmark programs
find_package(Boost 1.74 REQUIRED)                 # Boost.Odeint (header-only) for reference integrations
find_package(nlohmann_json 3 REQUIRED)            # JSON summaries
find_package(CLI11 REQUIRED)                      # command-line parsing of every program
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)   # scenario files (TOML)
