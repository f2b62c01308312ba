# The `wavanim` Python module (docs/pipeline.md#python): pybind11 from Debian
# for Debian's Python (/usr/bin/python3, whatever python3 comes first on
# PATH). Built into BUILD/python/wavanim (PYTHONPATH=BUILD/python imports it);
# `cmake --install BUILD --component python` puts it in Python's
# site-packages.
if(NOT DEFINED PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(PYTHON_EXECUTABLE /usr/bin/python3)
endif()
find_package(pybind11 CONFIG REQUIRED)
set(WAVANIM_PYTHON_EXECUTABLE ${PYTHON_EXECUTABLE} CACHE INTERNAL "the Python the module is built for (its tests run with it)")
pybind11_add_module(_wavanim src/module.cpp)
target_link_libraries(_wavanim PRIVATE wavanim_cli)
set_target_properties(_wavanim PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/wavanim)
wavanim_warnings(_wavanim)
foreach(file __init__.py __init__.pyi py.typed)
  configure_file(wavanim/${file} ${CMAKE_CURRENT_BINARY_DIR}/wavanim/${file} COPYONLY)
endforeach()
execute_process(COMMAND ${PYTHON_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                OUTPUT_VARIABLE WAVANIM_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
set(WAVANIM_PYTHON_INSTALL_DIR "${WAVANIM_PYTHON_SITE}" CACHE PATH "Where `cmake --install --component python` puts the wavanim package")
install(TARGETS _wavanim LIBRARY DESTINATION ${WAVANIM_PYTHON_INSTALL_DIR}/wavanim COMPONENT python)
install(FILES wavanim/__init__.py wavanim/__init__.pyi wavanim/py.typed DESTINATION ${WAVANIM_PYTHON_INSTALL_DIR}/wavanim COMPONENT python)
