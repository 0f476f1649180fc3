#pragma once
// Whether a window can be opened, decided before any GUI toolkit is touched: OpenCV's Qt
// backend aborts the whole process when it cannot reach a display, so the viewer checks first
// and fails with a message instead.
#include <optional>
#include <string>

namespace botlab::viewer {

// Why no window can be opened, or nullopt when one probably can. `display` and
// `wayland_display` are the values of DISPLAY and WAYLAND_DISPLAY (null or empty: unset).
//  - DISPLAY "[host]:N[.S]": the X server must accept a connection: the local socket
//    /tmp/.X11-unix/XN (also in the abstract namespace) when host is empty or "unix", else TCP
//    port 6000 + N on host (1 s timeout). A malformed DISPLAY is a problem too.
//  - Otherwise a non-empty WAYLAND_DISPLAY is accepted as is.
//  - Neither set: no display.
std::optional<std::string> display_problem(const char* display, const char* wayland_display);

// The same for this process's environment.
std::optional<std::string> display_problem();

}  // namespace botlab::viewer
