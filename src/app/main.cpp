// bricklayer: the editor. Natively a window (or, with --screenshot, a few frames into a PNG);
// under Emscripten the same program in a canvas, driven by the browser's frame loop.
#include <cstdio>
#include <new>

#include "app/app.h"

#ifdef __EMSCRIPTEN__
#include <emscripten.h>
#endif

int main(int argc, char** argv) {
  bl::AppOptions options;
  std::string error;
  if (!bl::parseAppOptions(argc, argv, options, error)) {
    std::fputs(bl::appUsage(), error == "help" ? stdout : stderr);
    if (error != "help") std::fprintf(stderr, "bricklayer: %s\n", error.c_str());
    return error == "help" ? 0 : 2;
  }
  // The one App: static so it outlives main() under Emscripten's main loop.
  static bl::App app(options);
  if (!app.init(error)) {
    std::fprintf(stderr, "bricklayer: %s\n", error.c_str());
    return 1;
  }
#ifdef __EMSCRIPTEN__
  // An allocation that fails in a frame is caught here: no exception reaches the browser's event
  // loop (it would stop the editor with a bare number in the console).
  emscripten_set_main_loop_arg([](void* a) {
    bl::App& app = *static_cast<bl::App*>(a);
    try {
      app.frame();
    } catch (const std::bad_alloc&) {
      app.frameOutOfMemory();
    }
  }, &app, 0, 1);
  return 0;
#else
  for (;;) {
    try {
      if (!app.frame()) break;
    } catch (const std::bad_alloc&) {
      app.frameOutOfMemory();
    }
  }
  return app.exitCode();
#endif
}
