cmake_minimum_required(VERSION 3.22)
project(bbplan VERSION 0.1.0 LANGUAGES CXX)

option(BBPLAN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BBPLAN_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# Sanitizers for every target (BBPLAN_SANITIZE=address,undefined scripts/test builds build-sanitize/
# with them); empty, the default, adds nothing. BBPLAN_FUZZ builds the libFuzzer targets of fuzz/
# (scripts/fuzz): clang only, and every target then carries address,undefined and fuzzer coverage.
set(BBPLAN_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list for every target, e.g. address,undefined (empty: none)")
option(BBPLAN_IPOPT_CLOCK "Give Ipopt a clock without system calls (src/deform/ipopt_clock.hpp)" ON)
option(BBPLAN_SKIP_MUMPS_SAVE_ESTIMATE "Skip MUMPS's estimate of a saved instance's size (src/deform/mumps_save_estimate.hpp)" ON)
option(BBPLAN_FUZZ "Build the libFuzzer targets of fuzz/ (clang only)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)  # before the targets: their install include directory uses it

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
if(BBPLAN_IPOPT_CLOCK AND IPOPT_LINK_LIBRARIES MATCHES "libipopt[^/;]*\\.a(;|$)")
  # a static libipopt binds its own clock (IpUtils.o defines it with other functions): no override
  message(WARNING "bbplan: Ipopt is linked statically; BBPLAN_IPOPT_CLOCK is turned off (src/deform/ipopt_clock.hpp)")
  set(BBPLAN_IPOPT_CLOCK OFF)
endif()
# MUMPS 5's save estimate, by the name gfortran gives it in 5.x, replaced through MUMPS's PLT: not
# for a static libdmumps (its calls are bound at link time) nor for a MUMPS that is not 5.x
find_path(BBPLAN_DMUMPS_INCLUDE dmumps_c.h PATH_SUFFIXES mumps MUMPS)
if(BBPLAN_DMUMPS_INCLUDE)
  file(STRINGS "${BBPLAN_DMUMPS_INCLUDE}/dmumps_c.h" BBPLAN_MUMPS_VERSION REGEX "^#define MUMPS_VERSION \"")
endif()
if(BBPLAN_SKIP_MUMPS_SAVE_ESTIMATE AND (NOT BBPLAN_MUMPS_VERSION MATCHES "\"5\\." OR IPOPT_LINK_LIBRARIES MATCHES "libdmumps[^/;]*\\.a(;|$)"))
  message(WARNING "bbplan: MUMPS is not a shared MUMPS 5 (${BBPLAN_MUMPS_VERSION}); BBPLAN_SKIP_MUMPS_SAVE_ESTIMATE is turned off (src/deform/mumps_save_estimate.hpp)")
  set(BBPLAN_SKIP_MUMPS_SAVE_ESTIMATE OFF)
endif()
find_package(NLopt REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(LAPACK REQUIRED)  # Bunch-Kaufman for the block LDL^T (src/deform/block_kkt_factorisation.hpp)
# SuiteSparse's LDL and AMD (libsuitesparse-dev): the reentrant linear solver given to Ipopt
# (src/deform/ldl_linear_solver.hpp); no CMake package of theirs in Debian, so the libraries by name
find_library(BBPLAN_LDL_LIBRARY ldl REQUIRED)
find_library(BBPLAN_AMD_LIBRARY amd REQUIRED)
set(BBPLAN_LDL_LIBRARIES ${BBPLAN_LDL_LIBRARY} ${BBPLAN_AMD_LIBRARY})

if(BBPLAN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BBPLAN_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  if(NOT BBPLAN_SANITIZE)
    set(BBPLAN_SANITIZE address,undefined)
  endif()
endif()
if(BBPLAN_SANITIZE)
  # frame pointers and line tables for the reports' stacks; a UBSan finding aborts (fails the test)
  add_compile_options(-fsanitize=${BBPLAN_SANITIZE} -fno-omit-frame-pointer -g)
  if(BBPLAN_SANITIZE MATCHES "(^|,)undefined(,|$)")
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
  add_link_options(-fsanitize=${BBPLAN_SANITIZE})
endif()
if(BBPLAN_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)  # coverage for libFuzzer in every library
endif()

# Warnings are a per-target interface, not a directory-wide setting.
add_library(bbplan_warnings INTERFACE)
target_compile_options(bbplan_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  # GCC 12 reports -Wrestrict false positives inside std::string's operator+ (GCC bug 105329).
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>)
target_compile_features(bbplan_warnings INTERFACE cxx_std_20)

add_subdirectory(src/core)
add_subdirectory(src/rikc)
add_subdirectory(src/instant)
add_subdirectory(src/selfmotion)
add_subdirectory(src/feasible)
add_subdirectory(src/deform)
add_subdirectory(src/roadmap)
add_subdirectory(src/arms)
add_subdirectory(src/global)
add_subdirectory(src/io)
add_subdirectory(src/sweep)
add_subdirectory(app)

if(BBPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BBPLAN_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(BBPLAN_FUZZ)
  add_subdirectory(fuzz)
endif()

set_target_properties(bbplan_rikc PROPERTIES EXPORT_NAME rikc)
set_target_properties(bbplan_instant PROPERTIES EXPORT_NAME instant)
set_target_properties(bbplan_io PROPERTIES EXPORT_NAME io)
set_target_properties(bbplan_warnings PROPERTIES EXPORT_NAME warnings)

# The CMake package: find_package(bbplan) and link bbplan::global (or any lower module). The
# libraries are static, so their private dependencies (Ipopt, NLopt) travel with the package:
# bbplanConfig.cmake finds them again. tests/consumer builds a project against an installed tree.
include(CMakePackageConfigHelpers)
set(BBPLAN_LIBRARIES bbplan_core bbplan_rikc bbplan_instant bbplan_selfmotion bbplan_feasible bbplan_deform bbplan_roadmap bbplan_arms
    bbplan_global bbplan_io bbplan_sweep)
if(BBPLAN_SANITIZE)
  # the static libraries need the sanitizer runtimes: an installed sanitized tree says so to its
  # consumers (tests/consumer)
  foreach(lib IN LISTS BBPLAN_LIBRARIES)
    target_link_options(${lib} INTERFACE -fsanitize=${BBPLAN_SANITIZE})
  endforeach()
endif()
install(TARGETS ${BBPLAN_LIBRARIES} bbplan_warnings EXPORT bbplanTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS bbplan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY src/core src/rikc src/instant src/selfmotion src/feasible src/deform src/roadmap src/arms src/global src/io src/sweep
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/bbplan FILES_MATCHING PATTERN "*.hpp")
install(EXPORT bbplanTargets NAMESPACE bbplan:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bbplan)
configure_package_config_file(cmake/bbplanConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/bbplanConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bbplan)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/bbplanConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/bbplanConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/bbplanConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bbplan)
