cmake_minimum_required(VERSION 3.25)
project(r2i2 VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

# Off for a user's build (a newer compiler's new warning must not stop it); scripts/setup.sh
# test and CI turn it on, for every build type.
option(R2I2_WERROR "Treat warnings as errors" OFF)
option(R2I2_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(R2I2_FUZZ "Also build tests/fuzz as libFuzzer fuzzers (clang; adds ASan+UBSan)" OFF)

add_compile_options(-Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes
                    -Wvla -Wformat=2 -Wno-unused-parameter)
add_compile_definitions(_XOPEN_SOURCE=700)   # POSIX 2008 plus M_PI and friends
if(R2I2_WERROR)
  add_compile_options(-Werror)
endif()
if(R2I2_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(R2I2_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "R2I2_FUZZ needs clang (libFuzzer): configure with -DCMAKE_C_COMPILER=clang")
  endif()
  # coverage feedback everywhere; the fuzz targets alone link libFuzzer's main
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- dependencies: every one found through its CMake package or pkg-config ----
find_package(PkgConfig REQUIRED)
find_package(SUNDIALS 6 REQUIRED CONFIG)
find_package(SuiteSparse REQUIRED)           # cmake/FindSuiteSparse.cmake (5.x ships no config)
find_package(GSL 2.6 REQUIRED)
find_package(GEOS 3.10 REQUIRED CONFIG)
find_package(cJSON REQUIRED CONFIG)
find_package(Gmsh REQUIRED)                  # cmake/FindGmsh.cmake (Debian ships no config)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5-serial)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(OpenMP REQUIRED COMPONENTS C)  # membrane force assembly

# ---- the library: infrastructure (src/) and physics (physics/) ----
file(GLOB_RECURSE R2I2_LIB_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/src/*.c ${CMAKE_CURRENT_SOURCE_DIR}/physics/*.c)
list(FILTER R2I2_LIB_SOURCES EXCLUDE REGEX "/src/cli/main\\.c$")
add_library(r2i2lib STATIC ${R2I2_LIB_SOURCES})
# the membrane hot loop (docs/performance.md): the force pass and the explicit step's
# velocity update; -O3 inlines the kernels; sqrt/atan2 need no errno
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/physics/membrane/forces.c
                            ${CMAKE_CURRENT_SOURCE_DIR}/physics/membrane/explicit.c PROPERTIES
                            COMPILE_OPTIONS "$<$<NOT:$<CONFIG:Debug>>:-O3>;-fno-math-errno")
target_include_directories(r2i2lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(r2i2lib PUBLIC
  R2I2_VERSION="${PROJECT_VERSION}"
  R2I2_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(r2i2lib PUBLIC
  SUNDIALS::cvode_shared SUNDIALS::ida_shared SUNDIALS::sunlinsolklu_shared
  SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixsparse_shared
  SuiteSparse::KLU SuiteSparse::CHOLMOD
  GSL::gsl GEOS::geos_c cjson Gmsh::gmsh
  PkgConfig::YAML PkgConfig::HDF5 PkgConfig::CAIRO OpenMP::OpenMP_C m)

# Optional: sweeps and studies across MPI ranks under mpirun (src/study/par.c)
option(R2I2_MPI "Use MPI for sweeps and studies when it is found" ON)
if(R2I2_MPI)
  find_package(MPI COMPONENTS C QUIET)
endif()
if(R2I2_MPI AND MPI_C_FOUND)
  target_link_libraries(r2i2lib PUBLIC MPI::MPI_C)
  target_compile_definitions(r2i2lib PUBLIC R2I2_HAVE_MPI=1)
  message(STATUS "MPI: sweeps and studies run across ranks under mpirun (${MPI_C_LIBRARY_VERSION_STRING})")
else()
  message(STATUS "MPI: not found or R2I2_MPI=OFF; sweeps and studies run on one rank")
endif()

add_executable(r2i2 src/cli/main.c)
target_link_libraries(r2i2 PRIVATE r2i2lib)

enable_testing()
add_subdirectory(tests)
