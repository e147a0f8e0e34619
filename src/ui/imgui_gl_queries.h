// Forced into ImGui's OpenGL backend in the web build (cmake/ThirdParty.cmake): its glGetIntegerv
// calls go to blImGuiGetIntegerv (imgui_host.cpp). In WebGL, reading the blend state or the
// scissor box is a synchronous round trip to the GPU process, which answers only once everything
// queued before it is done: the backend's seven such reads each frame cost 1.3-7 ms of the main
// thread's frame here (median 2.9 ms), waiting on the GPU process.
#pragma once
#ifdef __cplusplus
extern "C" {
#endif
void blImGuiGetIntegerv(unsigned int pname, int* data);
#ifdef __cplusplus
}
#endif
#define glGetIntegerv blImGuiGetIntegerv
