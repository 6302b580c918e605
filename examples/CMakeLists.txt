# Every examples/<dir>/ with its own CMakeLists.txt is added. Example programs parse their
# flags with CLI11 (target CLI11::CLI11) and call cimpc_set_warnings() on their targets.

# Globbing the CMakeLists.txt files themselves (not the folders) lets CONFIGURE_DEPENDS notice a
# CMakeLists.txt added to a folder that already existed.
file(GLOB cimpc_example_lists CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt")
list(SORT cimpc_example_lists)

set(cimpc_example_dirs "")
foreach(list_file IN LISTS cimpc_example_lists)
  get_filename_component(dir "${list_file}" DIRECTORY)
  list(APPEND cimpc_example_dirs "${dir}")
endforeach()
if(NOT cimpc_example_dirs)
  return()
endif()

find_package(CLI11 CONFIG REQUIRED)

foreach(dir IN LISTS cimpc_example_dirs)
  add_subdirectory("${dir}")
endforeach()
