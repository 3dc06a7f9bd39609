// The GLFW callbacks that end the frame wait (App::mark_event): input, focus, size and
// refresh. Other X events, such as the ones the software swap sends back under Xvfb,
// do not wake the loop.
#include <GLFW/glfw3.h>

#include "app.hpp"

namespace curvy::studio {

namespace {
void mark_event(GLFWwindow* w) { static_cast<App*>(glfwGetWindowUserPointer(w))->mark_event(); }
void on_cursor(GLFWwindow* w, double, double) { mark_event(w); }
void on_button(GLFWwindow* w, int, int, int) { mark_event(w); }
void on_scroll(GLFWwindow* w, double, double) { mark_event(w); }
void on_key(GLFWwindow* w, int, int, int, int) { mark_event(w); }
void on_char(GLFWwindow* w, unsigned) { mark_event(w); }
void on_flag(GLFWwindow* w, int) { mark_event(w); }
void on_size(GLFWwindow* w, int, int) { mark_event(w); }
void on_refresh(GLFWwindow* w) { mark_event(w); }
}  // namespace

void install_event_callbacks(GLFWwindow* w) {
  glfwSetCursorPosCallback(w, on_cursor);
  glfwSetMouseButtonCallback(w, on_button);
  glfwSetScrollCallback(w, on_scroll);
  glfwSetKeyCallback(w, on_key);
  glfwSetCharCallback(w, on_char);
  glfwSetWindowFocusCallback(w, on_flag);
  glfwSetCursorEnterCallback(w, on_flag);
  glfwSetFramebufferSizeCallback(w, on_size);
  glfwSetWindowRefreshCallback(w, on_refresh);
}

}  // namespace curvy::studio
