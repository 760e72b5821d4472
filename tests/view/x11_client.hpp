// x11_client.hpp: the two things the window tests ask the X server directly (Xlib's macros
// stay in x11_client.cpp, away from Eigen and gtest).
#pragma once

#include <string>

namespace hapto::test {

// the X server at `display` accepts a connection
bool x_display_answers(const std::string& display);
// send WM_DELETE_WINDOW to `window`, as a window manager does when the user closes it
bool x_close_window(const std::string& display, unsigned long window);

}  // namespace hapto::test
