pkg_check_modules(CHECK REQUIRED IMPORTED_TARGET check)

set(FM_SUITES element analytic fe deck solver failures study render identify transient exact link
    silent fit outputs blas determinant trajectory linkflex writers inputs study_link plant zeros
    response sim_error inertia drive sim_decks)
foreach(t ${FM_SUITES})
  add_executable(test_${t} test_${t}.c)
  target_link_libraries(test_${t} PRIVATE flexmodal PkgConfig::CHECK)
  target_compile_definitions(test_${t} PRIVATE
    FM_MESHES="${CMAKE_SOURCE_DIR}/meshes" FM_TESTDATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  add_test(NAME ${t} COMMAND test_${t})
  # one BLAS thread, as the command runs it (cli/main.c): the identification's
  # small dense SVDs and QRs only lose to thread start-up and, under ctest -j2,
  # to two suites' threads contending for two cores
  set_tests_properties(${t} PROPERTIES ENVIRONMENT "CK_DEFAULT_TIMEOUT=120;OPENBLAS_NUM_THREADS=1")
endforeach()

add_test(NAME cli_bad_input
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input.sh $<TARGET_FILE:flexmodal-cli>
          ${CMAKE_SOURCE_DIR}/meshes)

# What outputs do to what they land on: devices, FIFOs, modes, symlinks, signals,
# collisions, all-or-nothing (issue 13, items 1-6)
add_test(NAME cli_outputs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/outputs.sh $<TARGET_FILE:flexmodal-cli>
          ${CMAKE_SOURCE_DIR}/meshes)

# What fit, gap and modal print, against REFERENCE.md and Sect. 6, and the
# messages of the inputs they refuse
add_test(NAME cli_results
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/results.sh $<TARGET_FILE:flexmodal-cli>
          ${CMAKE_SOURCE_DIR}/meshes)

# statespace (issue 14): the plant against modal and closed forms, its bad
# inputs; and Octave's control package on the exported .mat (skipped, with the
# reason, where octave or octave-control is not installed)
add_test(NAME cli_statespace
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/statespace.sh $<TARGET_FILE:flexmodal-cli>)
add_test(NAME octave_plant
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/statespace.sh $<TARGET_FILE:flexmodal-cli> --octave)
set_tests_properties(octave_plant PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
# response (issue 14, stage 2): the exact response against statics and the
# reduced model, its bad inputs
add_test(NAME cli_response
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/response.sh $<TARGET_FILE:flexmodal-cli>
          ${CMAKE_SOURCE_DIR}/meshes)
# response (issue 14's acceptance): 10 modes against the exact response on
# three decks (Table 1, the stepped link with a point mass, the pre-tensioned
# link on a compliant hub): 1 % away from the zeros, the zeros to 5e-4; and
# response --plot's output rules
add_test(NAME cli_response_decks
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/response_decks.sh $<TARGET_FILE:flexmodal-cli>
          ${CMAKE_SOURCE_DIR}/meshes)

add_test(NAME valgrind_decks
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/valgrind_decks.sh $<TARGET_FILE:flexmodal-cli>
          ${CMAKE_SOURCE_DIR}/meshes)
set_tests_properties(valgrind_decks PROPERTIES SKIP_RETURN_CODE 77)

# Allocation-failure injection: the library's malloc family wrapped at link time.
add_executable(test_oom test_oom.c)
target_link_libraries(test_oom PRIVATE flexmodal PkgConfig::CHECK)
target_link_options(test_oom PRIVATE -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc
                    -Wl,--wrap=posix_memalign -Wl,--wrap=strdup -Wl,--wrap=strndup
                    -Wl,--wrap=asprintf)
add_test(NAME oom COMMAND test_oom)
set_tests_properties(oom PROPERTIES ENVIRONMENT "CK_DEFAULT_TIMEOUT=300;CK_FORK=no")

# the renderings are checked by parsing their JSON back
target_link_libraries(test_outputs PRIVATE PkgConfig::CJSON)
target_link_libraries(test_writers PRIVATE PkgConfig::CJSON)

# One BLAS/LAPACK build in every binary the build makes, seen from outside by the
# loader (each Check suite also checks its own process at start, tests/fm_test.h).
set(FM_ALL_BINARIES $<TARGET_FILE:flexmodal-cli> $<TARGET_FILE:bench_roots> $<TARGET_FILE:test_oom>)
foreach(t ${FM_SUITES})
  list(APPEND FM_ALL_BINARIES $<TARGET_FILE:test_${t}>)
endforeach()
add_test(NAME blas_once
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/blas_once.sh --plugin $<TARGET_FILE:flexmodal-plot>
          ${FM_ALL_BINARIES})

# The README's library example against an install of this build (pkg-config).
# (A sanitizer or coverage build's library needs its runtime in the user's link too.)
set(FM_USER_CFLAGS "")
if(FM_SANITIZE)
  set(FM_USER_CFLAGS "-fsanitize=address,undefined")
elseif(FM_COVERAGE)
  set(FM_USER_CFLAGS "--coverage")
endif()
add_test(NAME pkgconfig_user
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pkgconfig_user.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
          "${FM_USER_CFLAGS}")

# Every README figure regenerated from the built command and compared with README.md
# (docs/readme_figures.py --check; python3 standard library only)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME readme_figures
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/docs/readme_figures.py --check
          --bin $<TARGET_FILE:flexmodal-cli> --src ${CMAKE_SOURCE_DIR})
set_tests_properties(readme_figures PROPERTIES TIMEOUT 300)
