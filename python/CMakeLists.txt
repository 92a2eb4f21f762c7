# The Python module: `import granular` (docs/python.md).
#
# The package lands in ${CMAKE_CURRENT_BINARY_DIR} (build/release/python):
# granular/__init__.py and the stub beside the compiled granular/_granular*.so,
# so PYTHONPATH=build/release/python is enough; `cmake --install` puts the same
# package into Debian's site folder for /usr/local.
#
# A shared object needs position-independent code, so the engine's layers and
# the renderer are compiled with -fPIC here (for the programs too: one build of
# each). -fno-semantic-interposition keeps the calls inside them direct, as in
# the programs' -fPIE code: the teaching sweep runs as fast (docs/python.md,
# Speed).
list(TRANSFORM GRANULAR_LAYERS PREPEND granular_ OUTPUT_VARIABLE GRANULAR_ENGINE_LIBRARIES)
foreach(lib ${GRANULAR_ENGINE_LIBRARIES} granular_render)
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${lib} PRIVATE -fno-semantic-interposition)
endforeach()

file(GLOB GRANULAR_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no link-time optimisation of the bindings (the work is in the engine).
pybind11_add_module(_granular MODULE NO_EXTRAS ${GRANULAR_PYTHON_SOURCES})
target_include_directories(_granular PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(_granular PRIVATE granular_engine granular_render)
# The engine's symbols stay inside the module.
target_link_options(_granular PRIVATE -Wl,--exclude-libs,ALL)
set_target_properties(_granular PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/granular)

# The pure-Python half and the type stubs, copied beside the compiled half.
set(GRANULAR_PYTHON_FILES __init__.py __init__.pyi py.typed)
foreach(f ${GRANULAR_PYTHON_FILES})
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/granular/${f} ${CMAKE_CURRENT_BINARY_DIR}/granular/${f} COPYONLY)
endforeach()

set(GRANULAR_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where cmake --install puts the granular package, under the prefix")
install(TARGETS _granular LIBRARY DESTINATION ${GRANULAR_PYTHON_INSTALL_DIR}/granular)
foreach(f ${GRANULAR_PYTHON_FILES})
  install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/granular/${f} DESTINATION ${GRANULAR_PYTHON_INSTALL_DIR}/granular)
endforeach()

# The pytest suite (python/tests) with the interpreter the module was built for;
# the CLI's CSV is the reference, so the test needs the binary.
if(GRANULAR_BUILD_TESTS)
  add_test(NAME python.pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python.pytest PROPERTIES
    TIMEOUT 900
    LABELS python
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};GRANULAR_BINARY=$<TARGET_FILE:granular>;MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
endif()
