# A program using the installed C++ package:
#   cmake -S examples/cpp -B build/example -DCMAKE_PREFIX_PATH=<prefix ltlplan is installed in>
#   cmake --build build/example
#   build/example/plan_task examples/paper.json examples/paper_sequential.hoa
cmake_minimum_required(VERSION 3.18)
project(ltlplan_example LANGUAGES CXX)

find_package(ltlplan 0.1 REQUIRED)

add_executable(plan_task plan_task.cpp)
# ltlplan::ltlplan is the shared library; ltlplan::ltlplan_static the static one.
set(LTLPLAN_EXAMPLE_LIBRARY ltlplan::ltlplan CACHE STRING "ltlplan::ltlplan (shared) or ltlplan::ltlplan_static")
target_link_libraries(plan_task PRIVATE ${LTLPLAN_EXAMPLE_LIBRARY})
target_compile_options(plan_task PRIVATE -Wall -Wextra -Wpedantic)
