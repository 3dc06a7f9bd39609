# curvy-studio: Dear ImGui (Debian's libimgui-dev; its GLFW and OpenGL 3 backends
# are compiled here from the packaged sources), GLFW and OpenGL 3.3 via libepoxy.
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
# The desktop's file chooser (GTK 3, Debian's libgtk-3-dev) where the build finds it;
# without it the built-in ImGui dialog is the only one.
pkg_check_modules(GTK3 QUIET IMPORTED_TARGET gtk+-3.0)
if(GTK3_FOUND)
  set(CURVY_STUDIO_NATIVE_DIALOG native_dialog_gtk.cpp)
else()
  message(STATUS "curvy-studio: GTK 3 not found (libgtk-3-dev): built-in file dialog only")
  set(CURVY_STUDIO_NATIVE_DIALOG native_dialog_none.cpp)
endif()
set(IMGUI_BACKEND_DIR /usr/share/doc/libimgui-dev/examples/backends CACHE PATH
    "Dear ImGui backend sources (Debian libimgui-dev)")
find_path(IMGUI_BACKEND_INCLUDE imgui_impl_glfw.h PATHS /usr/include/imgui/backends REQUIRED)

# The backends are third-party code: built with their own flags, not ours.
add_library(curvy_imgui_backends STATIC
  ${IMGUI_BACKEND_DIR}/imgui_impl_glfw.cpp
  ${IMGUI_BACKEND_DIR}/imgui_impl_opengl3.cpp
)
target_include_directories(curvy_imgui_backends SYSTEM PUBLIC ${IMGUI_BACKEND_INCLUDE})
# One GL loader for the whole app: libepoxy, also for the backend.
target_compile_definitions(curvy_imgui_backends PRIVATE IMGUI_IMPL_OPENGL_LOADER_CUSTOM)
target_compile_options(curvy_imgui_backends PRIVATE -include epoxy/gl.h -w)
target_link_libraries(curvy_imgui_backends PUBLIC PkgConfig::IMGUI PkgConfig::GLFW PkgConfig::EPOXY)

# The app's pieces that need no window (the document, orientation folding,
# colours) in a library, so tests can link them.
add_library(curvy_studio_core STATIC
  document.cpp
  document_generate.cpp
  document_quality.cpp
  document_orient.cpp
  document_inject.cpp
  document_advice.cpp
  autosave.cpp
  rotation.cpp
  colormap.cpp
)
target_include_directories(curvy_studio_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(curvy_studio_core PUBLIC curvy_pipeline curvy_orient curvy_render curvy_saliency curvy_quality
  curvy_analysis curvy_inject curvy_flags Threads::Threads)

add_executable(curvy-studio
  main.cpp
  app.cpp
  event_callbacks.cpp
  panels.cpp
  camera.cpp
  viewer.cpp
  layer_view.cpp
  file_dialog.cpp
  ${CURVY_STUDIO_NATIVE_DIALOG}
  script.cpp
  script_orient.cpp
  orient_panel.cpp
  unsaved.cpp
  measure.cpp
)
target_link_libraries(curvy-studio PRIVATE curvy_studio_core curvy_imgui_backends curvy_flags
  CLI11::CLI11 nlohmann_json::nlohmann_json)
# ImGui's headers are not ours to warn about.
target_include_directories(curvy-studio SYSTEM PRIVATE /usr/include/imgui)
if(GTK3_FOUND)
  target_link_libraries(curvy-studio PRIVATE PkgConfig::GTK3)
endif()
