# the Python bindings: `import hapto` (docs/python.md). pybind11 from Debian
# (python3-pybind11), numpy arrays in and out (python3-numpy). The package builds into
# build/python/hapto/ (__init__.py beside the compiled _hapto), so PYTHONPATH=build/python
# imports it; `cmake --install` puts it where the system python3 finds it.
#
# The interpreter: the system python3 (/usr/bin/python3, which has Debian's pybind11 and
# numpy) unless HAPTO_PYTHON names another; a python3 earlier on PATH (pyenv, a venv) has
# neither.
if(EXISTS /usr/bin/python3)
  set(hapto_default_python /usr/bin/python3)
else()
  find_program(hapto_default_python NAMES python3 REQUIRED)
endif()
set(HAPTO_PYTHON ${hapto_default_python} CACHE FILEPATH "The python3 the bindings are built for")
set(PYTHON_EXECUTABLE ${HAPTO_PYTHON})  # what pybind11's FindPythonLibsNew uses
# pybind11's CMake files, as python3-pybind11 installs them (or pybind11 --cmakedir)
execute_process(COMMAND ${HAPTO_PYTHON} -c "import pybind11; print(pybind11.get_cmake_dir())"
                OUTPUT_VARIABLE hapto_pybind11_dir OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
find_package(pybind11 CONFIG REQUIRED HINTS ${hapto_pybind11_dir})

pybind11_add_module(_hapto MODULE
  src/module.cpp
  src/arrays.cpp
  src/errors_module.cpp
  src/device_module.cpp
  src/scene_module.cpp
  src/engine_module.cpp
  src/passivity_module.cpp
  src/recording_module.cpp
  src/probe_module.cpp
  src/eval_module.cpp
  src/py_device.cpp)
target_link_libraries(_hapto PRIVATE hapto::device hapto::engine hapto::lab hapto::view)
hapto_warnings(_hapto)
set(hapto_py_dir ${CMAKE_BINARY_DIR}/python/hapto)
set_target_properties(_hapto PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${hapto_py_dir})
# the pure-Python part of the package, copied beside the extension at every build
set(hapto_py_files __init__.py)
foreach(f ${hapto_py_files})
  configure_file(hapto/${f} ${hapto_py_dir}/${f} @ONLY)  # @PROJECT_VERSION@
endforeach()

# `cmake --install build` installs it with the rest (--component python: it alone).
# where the system python3 looks under the install prefix: Debian's python3 reads
# <prefix>/lib/python3.X/dist-packages (/usr/local, /usr), another its own platlib
execute_process(
  COMMAND ${HAPTO_PYTHON} -c
          "import sys, sysconfig\nv = 'python%d.%d' % sys.version_info[:2]\nif 'dist-packages' in sysconfig.get_path('platlib'):\n    print('lib/' + v + '/dist-packages')\nelse:\n    print(sysconfig.get_path('platlib', 'posix_prefix', vars={'base': '', 'platbase': ''}).lstrip('/'))"
  OUTPUT_VARIABLE hapto_python_site OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
set(HAPTO_PYTHON_INSTALL_DIR ${hapto_python_site} CACHE STRING
    "Where the hapto package installs, relative to CMAKE_INSTALL_PREFIX")
install(TARGETS _hapto LIBRARY DESTINATION ${HAPTO_PYTHON_INSTALL_DIR}/hapto COMPONENT python)
install(FILES ${hapto_py_dir}/__init__.py
        DESTINATION ${HAPTO_PYTHON_INSTALL_DIR}/hapto COMPONENT python)

# the pytest suites (tests/python/test_*.py), one CTest test per file. An instrumented
# module (the sanitizer builds) cannot load into the uninstrumented python3: not there.
if(HAPTO_BUILD_TESTS AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  enable_testing()  # (the top level enables it after the modules)
  file(GLOB hapto_py_tests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/python/test_*.py)
  foreach(t ${hapto_py_tests})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME Python.${name}
             COMMAND ${HAPTO_PYTHON} -m pytest -q -p no:cacheprovider ${t}
             WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
    set_tests_properties(Python.${name} PROPERTIES TIMEOUT 600 ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;HAPTO_BIN=$<TARGET_FILE:hapto>;HAPTO_SOURCE_DIR=${PROJECT_SOURCE_DIR};HAPTO_BINARY_DIR=${CMAKE_BINARY_DIR};HAPTO_PYTHON_INSTALL_DIR=${HAPTO_PYTHON_INSTALL_DIR};CMAKE_COMMAND=${CMAKE_COMMAND}")
  endforeach()
  # examples/python/: each run as a test, which passes when it exits 0 and its PNGs are
  # there and not empty (written afresh: the old ones are removed first)
  set(hapto_py_env "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
  set(hapto_py_out ${CMAKE_BINARY_DIR}/examples/python)
  add_test(NAME Example.Python.KDelayMap
           COMMAND sh -c "rm -f \"$2\" && \"$0\" \"$1\" \"$2\" && test -s \"$2\""
                   ${HAPTO_PYTHON} ${PROJECT_SOURCE_DIR}/examples/python/k_delay_map.py
                   ${hapto_py_out}/k_delay_map.png)
  add_test(NAME Example.Python.GravityFigs
           COMMAND sh -c "rm -f \"$2\"/fig1[01]_*.png && \"$0\" \"$1\" \"$2\" --quick && test -s \"$2\"/fig10_gravity_response.png && test -s \"$2\"/fig11_gravity_error.png"
                   ${HAPTO_PYTHON} ${PROJECT_SOURCE_DIR}/examples/python/gravity_figs.py
                   ${hapto_py_out})
  set_tests_properties(Example.Python.KDelayMap Example.Python.GravityFigs PROPERTIES
                       TIMEOUT 600 ENVIRONMENT "${hapto_py_env}")
endif()
