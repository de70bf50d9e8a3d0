pkg_check_modules(CHECK REQUIRED IMPORTED_TARGET check)

foreach(t element analytic fe deck solver failures study render identify transient exact link
          fit outputs trajectory)
  add_executable(test_${t} test_${t}.c)
  target_link_libraries(test_${t} PRIVATE flexmodal PkgConfig::CHECK)
  target_compile_definitions(test_${t} PRIVATE
    FM_MESHES="${CMAKE_SOURCE_DIR}/meshes" FM_TESTDATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  add_test(NAME ${t} COMMAND test_${t})
  set_tests_properties(${t} PROPERTIES ENVIRONMENT "CK_DEFAULT_TIMEOUT=120")
endforeach()

add_test(NAME cli_bad_input
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input.sh $<TARGET_FILE:flexmodal-cli>
          ${CMAKE_SOURCE_DIR}/meshes)

add_test(NAME valgrind_decks
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/valgrind_decks.sh $<TARGET_FILE:flexmodal-cli>
          ${CMAKE_SOURCE_DIR}/meshes)
set_tests_properties(valgrind_decks PROPERTIES SKIP_RETURN_CODE 77)

# Allocation-failure injection: the library's malloc family wrapped at link time.
add_executable(test_oom test_oom.c)
target_link_libraries(test_oom PRIVATE flexmodal PkgConfig::CHECK)
target_link_options(test_oom PRIVATE -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc
                    -Wl,--wrap=posix_memalign)
add_test(NAME oom COMMAND test_oom)
set_tests_properties(oom PROPERTIES ENVIRONMENT "CK_DEFAULT_TIMEOUT=300;CK_FORK=no")

# the renderings are checked by parsing their JSON back
target_link_libraries(test_outputs PRIVATE PkgConfig::CJSON)
