# The installable C++ package: find_package(ltlplan) gives
#   ltlplan::ltlplan         the shared library
#   ltlplan::ltlplan_static  the static library (position-independent)
# with the public headers under include/ltlplan, and the ltlplan-run executable.
include(CMakePackageConfigHelpers)

# The shared library is linked from the static library's objects (compiled once, with PIC).
add_library(ltlplan_shared SHARED $<TARGET_OBJECTS:ltlplan_core>)
add_library(ltlplan::ltlplan ALIAS ltlplan_shared)
set_target_properties(ltlplan_shared PROPERTIES
  OUTPUT_NAME ltlplan
  EXPORT_NAME ltlplan
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(ltlplan_shared PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/cpp/include>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ltlplan_shared PUBLIC Eigen3::Eigen PRIVATE fcl nlohmann_json::nlohmann_json yaml-cpp ${STB_LIBRARY})
target_compile_features(ltlplan_shared PUBLIC cxx_std_17)
target_compile_features(ltlplan_core PUBLIC cxx_std_17)
if(LTLPLAN_WITH_OMPL)
  target_link_libraries(ltlplan_shared PRIVATE ${OMPL_LIBRARIES})
endif()
if(LTLPLAN_SANITIZE OR LTLPLAN_BUILD_FUZZERS)
  target_link_options(ltlplan_shared PRIVATE ${LTLPLAN_SAN_FLAGS})
endif()

install(TARGETS ltlplan_shared ltlplan_core
  EXPORT ltlplanTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT ltlplan_runtime NAMELINK_COMPONENT ltlplan_development
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT ltlplan_development
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT ltlplan_runtime
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS ltlplan-run RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT ltlplan_runtime)

# Public headers: the project's own types (no nlohmann-json, nanoflann or FCL). json_formats.hpp
# (the formats as JSON documents), json_util.hpp (reading helpers of the sources) and json_io.hpp
# (ltlplan-run's config) are internal and not installed.
install(DIRECTORY cpp/include/ltlplan
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  COMPONENT ltlplan_development
  FILES_MATCHING PATTERN "*.hpp"
  PATTERN "json_formats.hpp" EXCLUDE
  PATTERN "json_util.hpp" EXCLUDE
  PATTERN "json_io.hpp" EXCLUDE)

set(LTLPLAN_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/ltlplan)
install(EXPORT ltlplanTargets
  NAMESPACE ltlplan::
  DESTINATION ${LTLPLAN_CMAKE_DIR}
  COMPONENT ltlplan_development)
configure_package_config_file(cmake/ltlplanConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/ltlplanConfig.cmake
  INSTALL_DESTINATION ${LTLPLAN_CMAKE_DIR})
# 0.x: minor versions may break the API.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ltlplanConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ltlplanConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/ltlplanConfigVersion.cmake
  DESTINATION ${LTLPLAN_CMAKE_DIR}
  COMPONENT ltlplan_development)
