#pragma once
// Entry point of regrasp-studio, with the headless hooks scripts and tests use.

namespace regrasp::gui {

/// Sets the OpenGL surface format OSG needs (compatibility profile, depth 24). Must run before
/// the QApplication is created.
void setDefaultSurfaceFormat();

/// The whole application: parses the command line, opens the window, runs the hooks
/// (--run-steps, --solve, --play-at, --screenshot ...), then the event loop unless a screenshot
/// was asked for. Returns the process exit code: 0 ok, 1 a requested solve failed, 2 bad input.
int runStudio(int argc, char** argv);

}  // namespace regrasp::gui
