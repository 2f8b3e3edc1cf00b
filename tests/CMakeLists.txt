# tests/: ctest suite.  Labels: unit (C), lua (Lua test files, runner/REPL), example,
# render, slow.  Default CI runs everything except `slow`.
#
#  tests/c/test_*.c         -> one C program each, label `unit`
#                              (test_render_* get label `render`)
#  tests/lua/test_*.lua     -> run by the `ballast` executable, label `lua`
#                              (test_render_* get label `render`)
#  tests/py/test_*.py       -> runner/REPL tests through a pseudo-terminal, label `lua`
#  examples/*.lua           -> run with BALLAST_SMALL=1, label `example`
# A test listed in BL_SLOW_TESTS also gets label `slow`.
set(BL_SLOW_TESTS "" CACHE STRING "tests labelled slow")
set(BL_TEST_ENV "BALLAST_QUIET=1;BALLAST_TEST_TMP=${CMAKE_BINARY_DIR}/test-tmp;BALLAST_SOURCE=${CMAKE_SOURCE_DIR};BALLAST_BIN=$<TARGET_FILE:ballast>")
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test-tmp)
if(BL_SANITIZE)
  # A sanitized ballast.so loaded by the (unsanitized) stock lua5.4 needs the runtimes
  # preloaded; test_runner.lua uses this for its stock-interpreter check.
  execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libasan.so
    OUTPUT_VARIABLE BL_LIBASAN OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libubsan.so
    OUTPUT_VARIABLE BL_LIBUBSAN OUTPUT_STRIP_TRAILING_WHITESPACE)
  list(APPEND BL_TEST_ENV "BALLAST_SANITIZER_PRELOAD=${BL_LIBASAN} ${BL_LIBUBSAN}")
endif()

function(bl_label name default)
  set(labels ${default})
  if(name MATCHES "render")
    set(labels render)
  endif()
  if(name IN_LIST BL_SLOW_TESTS)
    list(APPEND labels slow)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${labels}" ENVIRONMENT "${BL_TEST_ENV}"
    TIMEOUT 900)
endfunction()

file(GLOB C_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/c/test_*.c)
# bl_c_test(src test-name label [launcher...]): one C test program and its ctest entry
function(bl_c_test src test label)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/c)
  target_link_libraries(${name} PRIVATE blcore blrender)
  target_compile_definitions(${name} PRIVATE BL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    BL_TEST_TMP="${CMAKE_BINARY_DIR}/test-tmp")
  add_test(NAME ${test} COMMAND ${ARGN} $<TARGET_FILE:${name}>
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/test-tmp)
  bl_label(${test} ${label})
endfunction()

foreach(src ${C_TESTS})
  get_filename_component(name ${src} NAME_WE)
  bl_c_test(${src} c_${name} unit)
endforeach()

file(GLOB LUA_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lua/test_*.lua)
foreach(src ${LUA_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_test(NAME lua_${name} COMMAND ballast ${src}
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/test-tmp)
  bl_label(lua_${name} lua)
endforeach()

find_program(BL_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
file(GLOB PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/py/test_*.py)
foreach(src ${PY_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_test(NAME py_${name} COMMAND ${BL_PYTHON3} ${src}
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/test-tmp)
  bl_label(py_${name} lua)
endforeach()

# tests/mpi/: the MPI backend and the distributed sweeps (docs/mpi.md), run on 2 ranks by
# mpirun (label `mpi`); built only with the backend (core/CMakeLists.txt BL_HAVE_MPI).
# Root (CI machines) must be allowed explicitly by Open MPI; --oversubscribe: a machine
# with one core still runs the 2 ranks.
if(BL_HAVE_MPI)
  set(BL_MPIRUN ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe)
  set(BL_MPI_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  file(GLOB MPI_C_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_*.c)
  foreach(src ${MPI_C_TESTS})
    get_filename_component(name ${src} NAME_WE)
    bl_c_test(${src} mpi_${name} mpi ${BL_MPIRUN})
    set_property(TEST mpi_${name} APPEND PROPERTY ENVIRONMENT "${BL_MPI_ENV}")
  endforeach()
  file(GLOB MPI_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_*.py)
  foreach(src ${MPI_PY_TESTS})
    get_filename_component(name ${src} NAME_WE)
    add_test(NAME mpi_${name} COMMAND ${BL_PYTHON3} ${src}
      WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/test-tmp)
    bl_label(mpi_${name} mpi)
    set_property(TEST mpi_${name} APPEND PROPERTY ENVIRONMENT "${BL_MPI_ENV};BL_MPIEXEC=${MPIEXEC_EXECUTABLE}")
  endforeach()
endif()

file(GLOB EXAMPLES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/examples/*.lua)
foreach(src ${EXAMPLES})
  get_filename_component(name ${src} NAME_WE)
  # a fresh output folder each run: the studies keep finished cases, and a test must not
  # pass on an earlier run's files
  set(exdir ${CMAKE_BINARY_DIR}/test-tmp/example_${name})
  add_test(NAME example_${name}
    COMMAND sh -c "rm -rf '${exdir}' && exec '$<TARGET_FILE:ballast>' '${src}' '${exdir}'"
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/test-tmp)
  bl_label(example_${name} example)
  set_property(TEST example_${name} APPEND PROPERTY ENVIRONMENT "BALLAST_SMALL=1")
endforeach()
