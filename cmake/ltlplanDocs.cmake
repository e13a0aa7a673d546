# The `docs` target: the C++ API reference (Doxygen, configured by docs/Doxyfile) in
# build/docs/cpp/html of the source tree.
find_package(Doxygen REQUIRED)
add_custom_target(docs
  COMMAND ${CMAKE_COMMAND} -E make_directory build/docs/cpp
  COMMAND ${DOXYGEN_EXECUTABLE} docs/Doxyfile
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  COMMENT "C++ API reference (Doxygen) in ${CMAKE_CURRENT_SOURCE_DIR}/build/docs/cpp/html"
  VERBATIM)
