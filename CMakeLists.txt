cmake_minimum_required(VERSION 3.18)
project(flexmodal VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(FM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FM_WERROR "Treat warnings as errors" OFF)
option(FM_COVERAGE "Instrument for gcov/lcov line and branch coverage" OFF)
option(FM_FUZZ "Build the libFuzzer harnesses (clang only)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion)
add_compile_definitions(_POSIX_C_SOURCE=200809L)
if(FM_WERROR)
  add_compile_options(-Werror)
endif()
if(FM_COVERAGE)
  add_compile_options(--coverage -O0)
  add_link_options(--coverage)
endif()
if(FM_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
pkg_check_modules(OPENBLAS REQUIRED IMPORTED_TARGET openblas)
pkg_check_modules(ARPACK REQUIRED IMPORTED_TARGET arpack)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)

include(GNUInstallDirs)

set(FM_HEADERS
  fem/fm_base.h fem/fm_model.h fem/fm_fem.h
  modal/fm_analytic.h modal/fm_modal.h modal/fm_shift.h modal/fm_run.h modal/fm_study.h
  io/fm_io.h io/fm_plot.h io/fm_validate.h io/fm_studyio.h)

add_library(flexmodal
  fem/base.c fem/model.c fem/element.c fem/assemble.c fem/flex.c fem/energy.c fem/coarsen.c fem/products.c
  modal/analytic.c modal/modes.c modal/dense.c modal/sparse.c modal/refine.c modal/checks.c modal/sturm.c modal/shift.c modal/slice.c modal/run.c modal/study.c
  io/deck.c io/write.c io/atomic.c io/plot.c io/validate.c io/study_write.c)
target_include_directories(flexmodal PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/fem>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/modal>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/io>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/flexmodal>)
target_link_libraries(flexmodal
  PUBLIC PkgConfig::LAPACKE PkgConfig::OPENBLAS m
  PRIVATE PkgConfig::INIH PkgConfig::CJSON PkgConfig::ARPACK PkgConfig::PLPLOT ${CHOLMOD_LIBRARY})
target_include_directories(flexmodal PRIVATE ${CHOLMOD_INCLUDE_DIR})
set_target_properties(flexmodal PROPERTIES
  PUBLIC_HEADER "${FM_HEADERS}" VERSION ${PROJECT_VERSION} SOVERSION 0)

add_executable(flexmodal-cli cli/main.c cli/cmd_modal.c cli/cmd_converge.c cli/cmd_sweep.c
  cli/cmd_shapes.c cli/cmd_validate.c cli/args.c)
target_link_libraries(flexmodal-cli PRIVATE flexmodal)
set_target_properties(flexmodal-cli PROPERTIES OUTPUT_NAME flexmodal)
target_compile_definitions(flexmodal-cli PRIVATE
  FM_DEFAULT_DECK="${CMAKE_INSTALL_FULL_DATADIR}/flexmodal/meshes/steel_cable.ini"
  FM_SOURCE_DECK="${CMAKE_CURRENT_SOURCE_DIR}/meshes/steel_cable.ini"
  FM_DEFAULT_DATA="${CMAKE_INSTALL_FULL_DATADIR}/flexmodal/paper_reference.csv"
  FM_SOURCE_DATA="${CMAKE_CURRENT_SOURCE_DIR}/tests/data/paper_reference.csv")

install(TARGETS flexmodal flexmodal-cli
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  PUBLIC_HEADER DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/flexmodal)
install(DIRECTORY meshes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/flexmodal/meshes
  FILES_MATCHING PATTERN "*.ini")
install(FILES tests/data/paper_reference.csv DESTINATION ${CMAKE_INSTALL_DATADIR}/flexmodal)
configure_file(flexmodal.pc.in flexmodal.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/flexmodal.pc
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

add_executable(bench_roots bench/roots.c)
target_link_libraries(bench_roots PRIVATE flexmodal)

if(FM_FUZZ)
  add_executable(fuzz_deck tests/fuzz/fuzz_deck.c)
  target_link_libraries(fuzz_deck PRIVATE flexmodal)
  target_link_options(fuzz_deck PRIVATE -fsanitize=fuzzer)
endif()
