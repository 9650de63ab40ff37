// regrasp-studio: the desktop studio (everything lives in libregrasp_gui).
#include "regrasp/gui/studio.h"

int main(int argc, char** argv) { return regrasp::gui::runStudio(argc, argv); }
