# Python 3 and pybind11 for the Python package (python/, docs/python.md); sets
# AIDRIVE_PYTHON_FOUND, and AIDRIVE_PYTHON (the interpreter the tests run).
#
# The interpreter is Debian's python3 (/usr/bin/python3) unless Python3_EXECUTABLE is given:
# python3-numpy, python3-pandas, python3-pytest and python3-matplotlib install for that one,
# while another python3 earlier on PATH (pyenv, a virtualenv) usually lacks them.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 CONFIG)  # after Python3: pybind11 then uses Python3's targets
endif()
set(AIDRIVE_PYTHON_FOUND OFF)
set(aidrive_python_missing "")
if(NOT Python3_FOUND)
  set(aidrive_python_missing "Python 3 with its headers (python3-dev)")
elseif(NOT pybind11_FOUND)
  set(aidrive_python_missing "pybind11 (pybind11-dev)")
else()
  # What the package and its tests import at run time.
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy, pytest"
                  RESULT_VARIABLE aidrive_python_imports OUTPUT_QUIET ERROR_QUIET)
  if(NOT aidrive_python_imports EQUAL 0)
    set(aidrive_python_missing "numpy and pytest for ${Python3_EXECUTABLE} (python3-numpy, python3-pytest)")
  endif()
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pandas, matplotlib"
                  RESULT_VARIABLE aidrive_python_extras OUTPUT_QUIET ERROR_QUIET)
  if(AIDRIVE_REQUIRE_ALL AND NOT aidrive_python_extras EQUAL 0)
    set(aidrive_python_missing "pandas and matplotlib for ${Python3_EXECUTABLE} (python3-pandas, python3-matplotlib)")
  endif()
endif()
if(aidrive_python_missing STREQUAL "")
  set(AIDRIVE_PYTHON_FOUND ON)
  set(AIDRIVE_PYTHON ${Python3_EXECUTABLE})
  message(STATUS "aidrive: the Python package builds for ${Python3_EXECUTABLE} (${Python3_VERSION})")
elseif(AIDRIVE_REQUIRE_ALL)
  message(FATAL_ERROR "aidrive: AIDRIVE_REQUIRE_ALL=ON, but the Python package lacks "
                      "${aidrive_python_missing} (scripts/install-deps.sh installs it; or "
                      "-DAIDRIVE_WITH_PYTHON=OFF)")
else()
  message(WARNING "aidrive: the Python package is skipped: it lacks ${aidrive_python_missing} "
                  "(scripts/install-deps.sh installs it)")
endif()
