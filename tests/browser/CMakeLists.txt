# The 3D view's tests that are not GoogleTest (docs/view.md), added from tools/view/view.cmake:
#   view_browser      the pages of `gyrogauss view` in headless Chromium (view_test.py)
#   path_export_vtk   simulate -o .vtk / .ply read back by python3-vtk9 (path_vtk_test.py)
# Both exit 77 (skipped, saying why) without chromium or python3-vtk9.
get_filename_component(GG_SHARED_MESHES ${CMAKE_SOURCE_DIR}/../shared/meshes ABSOLUTE)
if(EXISTS /usr/bin/python3)
  add_test(NAME view_browser
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/view_test.py --binary $<TARGET_FILE:gyrogauss>
                   --out ${CMAKE_CURRENT_BINARY_DIR}/view_browser --meshes ${GG_SHARED_MESHES}
                   --meshes ${CMAKE_SOURCE_DIR}/meshes)
  set_tests_properties(view_browser PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 FAIL_REGULAR_EXPRESSION "^FAIL|\nFAIL")
  add_test(NAME path_export_vtk
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/path_vtk_test.py --binary $<TARGET_FILE:gyrogauss>
                   --out ${CMAKE_CURRENT_BINARY_DIR}/path_export_vtk)
  set_tests_properties(path_export_vtk PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 FAIL_REGULAR_EXPRESSION "^FAIL|\nFAIL")
else()
  message(STATUS "no /usr/bin/python3: the view's browser and VTK tests are skipped")
endif()
