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
find_package(Threads REQUIRED)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
# BLAS and LAPACK by their generic sonames only (libblas.so.3, liblapack.so.3),
# as liblapacke, libarpack and libcholmod link them: every library in a process
# then takes the one implementation the loader finds for those names (Debian's
# alternatives, or LD_LIBRARY_PATH).  Never -lopenblas, never a pkg-config
# openblas target: its -L to one variant's directory becomes a RUNPATH, and a
# binary with one variant's libopenblas.so.0 under another's libblas.so.3 dies
# with "undefined symbol" (fm_blas.h).
find_library(FM_LAPACK_LIBRARY NAMES lapack REQUIRED)
find_library(FM_BLAS_LIBRARY NAMES blas REQUIRED)
foreach(lib FM_LAPACK_LIBRARY FM_BLAS_LIBRARY)
  get_filename_component(dir "${${lib}}" DIRECTORY)
  if(NOT dir IN_LIST CMAKE_C_IMPLICIT_LINK_DIRECTORIES)
    message(FATAL_ERROR "${${lib}} is not in a system library directory: linking it would "
      "put a RUNPATH into one BLAS build's directory (see io/fm_blas.h)")
  endif()
endforeach()
pkg_check_modules(ARPACK REQUIRED IMPORTED_TARGET arpack)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
# the plant as a MATLAB/Octave .mat file (statespace)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)

include(GNUInstallDirs)

set(FM_HEADERS
  fem/fm_base.h fem/fm_model.h fem/fm_fem.h
  modal/exact/fm_analytic.h modal/solvers/fm_modal.h modal/solvers/fm_shift.h modal/solvers/fm_run.h modal/studies/fm_study.h
  io/fm_io.h io/fm_plot.h io/fm_validate.h io/fm_studyio.h
  io/fm_table.h modal/signal/fm_identify.h io/fm_identio.h
  fem/fm_motion.h fem/fm_cable.h modal/time/fm_transient.h io/fm_simio.h
  fem/fm_link.h modal/exact/fm_exact.h fem/fm_linkfe.h fem/fm_linkflex.h modal/solvers/fm_linkmodes.h io/fm_linkio.h
  modal/studies/fm_fit.h modal/studies/fm_gap.h io/fm_gapio.h io/fm_blas.h modal/control/fm_plant.h io/fm_plantio.h modal/control/fm_response.h
  io/fm_responseio.h)

set(FM_SOURCES
  fem/base.c fem/model.c fem/element.c fem/assemble.c fem/flex.c fem/energy.c fem/coarsen.c
  fem/products.c fem/geometric.c fem/motion.c fem/cable.c fem/link_fe.c fem/link_flex.c fem/link.c
  fem/text.c
  modal/solvers/modes.c modal/solvers/dense.c modal/solvers/sparse.c modal/solvers/refine.c
  modal/solvers/checks.c modal/solvers/sturm.c modal/solvers/shift.c modal/solvers/slice.c
  modal/solvers/run.c modal/solvers/inertia.c modal/solvers/link_modes.c modal/solvers/link_sturm.c
  modal/solvers/link_run.c
  modal/exact/exact.c modal/exact/exact_member.c modal/exact/analytic.c modal/exact/brent.c
  modal/exact/exact_zeros.c
  modal/time/transient.c modal/time/integrate.c modal/time/band_chol.c modal/time/transient_post.c
  modal/time/transient_err.c
  modal/signal/identify.c modal/signal/identify_pencil.c modal/signal/pencil.c
  modal/signal/stabilize.c modal/signal/fit.c
  modal/studies/study.c modal/studies/study_link.c modal/studies/sweep_link.c
  modal/studies/shapes.c modal/studies/fit_link.c modal/studies/gap.c
  modal/control/plant.c modal/control/plant_zeros.c modal/control/response.c
  io/deck.c io/deck_keys.c io/deck_link.c io/deck_hub.c io/deck_sim.c io/write.c io/atomic.c
  io/plot.c io/validate.c io/study_write.c io/table.c io/response_plot.c io/identify_write.c
  io/deck_motion.c io/sim_write.c io/link_write.c io/deck_guard.c io/gap_write.c io/fit_write.c
  io/blas.c io/outset.c io/textline.c io/plant_write.c io/out_table.c)
set(FM_INCLUDES
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/fem>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/modal/solvers>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/modal/exact>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/modal/time>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/modal/signal>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/modal/studies>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/modal/control>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/io>)

# The numerics, compiled once: the installed static library and the command
# both take these objects.
add_library(flexmodal_obj OBJECT ${FM_SOURCES})
target_include_directories(flexmodal_obj PUBLIC ${FM_INCLUDES}
  PRIVATE ${CHOLMOD_INCLUDE_DIR} ${INIH_INCLUDE_DIRS} ${CJSON_INCLUDE_DIRS} ${ARPACK_INCLUDE_DIRS}
          ${LAPACKE_INCLUDE_DIRS} ${FFTW3_INCLUDE_DIRS} ${MATIO_INCLUDE_DIRS})
target_compile_definitions(flexmodal_obj PRIVATE
  FM_PLOT_MODULE_INSTALLED="${CMAKE_INSTALL_FULL_LIBDIR}/flexmodal/libflexmodal-plot.so"
  FM_PLOT_MODULE_BUILD="${CMAKE_CURRENT_BINARY_DIR}/libflexmodal-plot.so")

add_library(flexmodal STATIC $<TARGET_OBJECTS:flexmodal_obj>)
target_include_directories(flexmodal PUBLIC ${FM_INCLUDES}
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/flexmodal>)
target_link_libraries(flexmodal
  PUBLIC PkgConfig::LAPACKE ${FM_LAPACK_LIBRARY} ${FM_BLAS_LIBRARY} m ${CMAKE_DL_LIBS}
  PRIVATE PkgConfig::INIH PkgConfig::CJSON PkgConfig::ARPACK PkgConfig::FFTW3 PkgConfig::MATIO
          ${CHOLMOD_LIBRARY})
set_target_properties(flexmodal PROPERTIES PUBLIC_HEADER "${FM_HEADERS}")

# Figures: PLplot in a plugin that fm_plot loads on first use, so PLplot and
# its dozen libraries are not loaded by every run.
add_library(flexmodal-plot MODULE io/plot_plplot.c)
target_include_directories(flexmodal-plot PRIVATE ${FM_INCLUDES})
target_link_libraries(flexmodal-plot PRIVATE PkgConfig::PLPLOT m)
set_target_properties(flexmodal-plot PROPERTIES PREFIX "lib")
add_dependencies(flexmodal flexmodal-plot)

add_executable(flexmodal-cli cli/main.c cli/cmd_modal.c cli/cmd_converge.c cli/cmd_sweep.c
  cli/cmd_shapes.c cli/cmd_validate.c cli/cmd_identify.c cli/cmd_simulate.c cli/cmd_fit.c
  cli/cmd_gap.c cli/cmd_statespace.c cli/cmd_response.c cli/plant_opts.c cli/args.c)
set_target_properties(flexmodal-cli PROPERTIES OUTPUT_NAME flexmodal)
target_compile_definitions(flexmodal-cli PRIVATE
  FM_DEFAULT_DECK="${CMAKE_INSTALL_FULL_DATADIR}/flexmodal/meshes/steel_cable.ini"
  FM_SOURCE_DECK="${CMAKE_CURRENT_SOURCE_DIR}/meshes/steel_cable.ini"
  FM_DEFAULT_DATA="${CMAKE_INSTALL_FULL_DATADIR}/flexmodal/paper_reference.csv"
  FM_SOURCE_DATA="${CMAKE_CURRENT_SOURCE_DIR}/tests/data/paper_reference.csv")

# The command links single-threaded OpenBLAS, LAPACKE, ARPACK and CHOLMOD
# statically when their archives are there: loading them as shared libraries
# costs more than a whole small analysis (measured: 12 ms against 4.4 ms for
# the default deck).  The solver's BLAS work is single-threaded by design.
option(FM_STATIC_CLI "Link the command with static OpenBLAS (serial), LAPACKE, ARPACK, CHOLMOD" ON)
set(FM_ARCH ${CMAKE_LIBRARY_ARCHITECTURE})
find_file(FM_OPENBLAS_A libopenblas.a PATHS /usr/lib/${FM_ARCH}/openblas-serial NO_DEFAULT_PATH)
set(FM_STATIC_LIBS "")
foreach(lib lapacke arpack cholmod amd colamd camd ccolamd suitesparseconfig inih)
  find_file(FM_${lib}_A lib${lib}.a PATHS /usr/lib/${FM_ARCH} NO_DEFAULT_PATH)
  list(APPEND FM_STATIC_LIBS ${FM_${lib}_A})
endforeach()
# FFTW (identify's spectrum): its archive when there, else the shared library
find_file(FM_fftw3_A libfftw3.a PATHS /usr/lib/${FM_ARCH} NO_DEFAULT_PATH)
if(FM_fftw3_A)
  set(FM_FFTW_CLI ${FM_fftw3_A})
else()
  set(FM_FFTW_CLI PkgConfig::FFTW3)
endif()
find_library(FM_METIS NAMES metis libmetis.so.5)
find_library(FM_GFORTRAN NAMES gfortran libgfortran.so.5)
find_library(FM_GOMP NAMES gomp libgomp.so.1)
set(FM_STATIC_OK ${FM_STATIC_CLI})
foreach(f FM_OPENBLAS_A FM_lapacke_A FM_arpack_A FM_cholmod_A FM_amd_A FM_colamd_A FM_camd_A
          FM_ccolamd_A FM_suitesparseconfig_A FM_inih_A FM_METIS FM_GFORTRAN FM_GOMP)
  if(NOT ${f})
    set(FM_STATIC_OK OFF)
  endif()
endforeach()
if(FM_STATIC_OK)
  message(STATUS "flexmodal command: static OpenBLAS (serial), LAPACKE, ARPACK, CHOLMOD")
  target_include_directories(flexmodal-cli PRIVATE ${FM_INCLUDES})
  target_link_libraries(flexmodal-cli PRIVATE $<TARGET_OBJECTS:flexmodal_obj> ${FM_STATIC_LIBS}
    ${FM_FFTW_CLI} ${FM_OPENBLAS_A} PkgConfig::CJSON PkgConfig::MATIO ${FM_METIS} ${FM_GOMP} ${FM_GFORTRAN} Threads::Threads m
    ${CMAKE_DL_LIBS})
  # not position-independent: the loader would otherwise relocate OpenBLAS's
  # dispatch tables at every start (about a millisecond here)
  target_link_options(flexmodal-cli PRIVATE -no-pie)
  target_compile_definitions(flexmodal-cli PRIVATE
    FM_LINKED_BLAS="OpenBLAS static ${FM_OPENBLAS_A}")
  add_dependencies(flexmodal-cli flexmodal-plot)
else()
  message(STATUS "flexmodal command: shared libraries")
  target_link_libraries(flexmodal-cli PRIVATE flexmodal)
endif()

install(TARGETS flexmodal-plot LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/flexmodal)
install(TARGETS flexmodal flexmodal-cli
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  PUBLIC_HEADER DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/flexmodal)
install(DIRECTORY meshes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/flexmodal/meshes
  FILES_MATCHING PATTERN "*.ini")
install(FILES tests/data/paper_reference.csv DESTINATION ${CMAKE_INSTALL_DATADIR}/flexmodal)
# The pkg-config file finds its prefix from where it is installed (${pcfiledir}),
# so `cmake --install build --prefix DIR` gives a working DIR/.../pkgconfig.
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  set(FM_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
else()
  file(RELATIVE_PATH FM_PC_UP "/root/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/root")
  string(REGEX REPLACE "/$" "" FM_PC_UP "${FM_PC_UP}")
  set(FM_PC_PREFIX "\${pcfiledir}/${FM_PC_UP}")
endif()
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
  add_executable(fuzz_refdata tests/fuzz/fuzz_refdata.c)
  target_link_libraries(fuzz_refdata PRIVATE flexmodal)
  target_link_options(fuzz_refdata PRIVATE -fsanitize=fuzzer)
  add_executable(fuzz_table tests/fuzz/fuzz_table.c)
  target_link_libraries(fuzz_table PRIVATE flexmodal)
  target_link_options(fuzz_table PRIVATE -fsanitize=fuzzer)
endif()
