// Forced into ImGui's OpenGL backend in the web build (cmake/ThirdParty.cmake): its glGetIntegerv
// calls go to blImGuiGetIntegerv (imgui_host.cpp). In WebGL, reading the blend state or the
// scissor box is a synchronous round trip to the GPU process, which answers only once everything
// queued before it is done: the backend's seven such reads each frame held the main thread while
// the scene was rastered or a big buffer allocated (a quarter of a second when a 100k-cube model
// opens), where it could have gone on with its own work.
#pragma once
#ifdef __cplusplus
extern "C" {
#endif
void blImGuiGetIntegerv(unsigned int pname, int* data);
#ifdef __cplusplus
}
#endif
#define glGetIntegerv blImGuiGetIntegerv
