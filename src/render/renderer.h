// The GL renderer of the 3D views (main view and the next-cube preview). It draws what it is
// given - meshes, overlays, grid and axes - and knows nothing of the editor or of ImGui.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "core/mesh/poly_mesh.h"
#include "render/mesh_buffers.h"
#include "render/view.h"

namespace bl::render {

// Colours of the drawing (thesis figures: black cube edges, orange subdivision edges, red selection).
namespace palette {
inline const glm::vec4 kBackground{0.27f, 0.28f, 0.30f, 1.0f};
inline const glm::vec4 kCubeEdge{0.02f, 0.02f, 0.02f, 1.0f};
inline const glm::vec4 kSubdivEdge{1.0f, 0.55f, 0.08f, 0.55f};  // lighter: there are many
inline const glm::vec4 kSelected{0.95f, 0.08f, 0.06f, 1.0f};
inline const glm::vec4 kHover{1.0f, 0.85f, 0.45f, 0.35f};
inline const glm::vec4 kBoundingBox{1.0f, 0.9f, 0.3f, 1.0f};
}  // namespace palette

struct ColorVertex {
  glm::vec3 pos;
  glm::vec4 color;
};

// Coloured vertices drawn unlit: overlays (hover, selected edges and vertices, boxes).
class ColorBatch {
 public:
  ColorBatch() = default;
  ColorBatch(const ColorBatch&) = delete;
  ColorBatch& operator=(const ColorBatch&) = delete;
  ~ColorBatch();
  void set(const std::vector<ColorVertex>& vertices);
  size_t size() const { return count_; }

 private:
  friend class Renderer;
  void ensure();
  unsigned vao_ = 0, vbo_ = 0;
  size_t count_ = 0;
};

// Long one-pixel lines (the grid and the axes): each vertex also carries the other end of its
// line, and the vertex shader moves an end that lies behind the near plane onto it, as clipping
// would. Some WebGL rasterisers (ANGLE on SwiftShader) drop a whole line with an end behind the
// eye instead of clipping it; cut into short pieces instead, the grid took 40,000 vertices and
// 12 ms of a software GPU's frame, where it takes two a line now.
class ClippedLines {
 public:
  ClippedLines() = default;
  ClippedLines(const ClippedLines&) = delete;
  ClippedLines& operator=(const ClippedLines&) = delete;
  ~ClippedLines();
  // Pairs of endpoints, as for GL_LINES.
  void set(const std::vector<ColorVertex>& segments);
  size_t size() const { return count_; }

 private:
  friend class Renderer;
  unsigned vao_ = 0, vbo_ = 0;
  size_t count_ = 0;
};

// Lines drawn several pixels wide (WebGL2 and GL core draw GL_LINES one pixel wide only):
// each segment becomes a screen-aligned quad in the vertex shader. Selected and hovered edges.
class ThickLines {
 public:
  ThickLines() = default;
  ThickLines(const ThickLines&) = delete;
  ThickLines& operator=(const ThickLines&) = delete;
  ~ThickLines();
  // Pairs of endpoints, as for GL_LINES.
  void set(const std::vector<ColorVertex>& segments);
  size_t size() const { return count_; }

 private:
  friend class Renderer;
  unsigned vao_ = 0, vbo_ = 0;
  size_t count_ = 0;  // vertices (6 per segment)
};

// An offscreen colour + depth target (the preview window), shown by the UI as a texture.
class RenderTarget {
 public:
  RenderTarget() = default;
  RenderTarget(const RenderTarget&) = delete;
  RenderTarget& operator=(const RenderTarget&) = delete;
  ~RenderTarget();
  void resize(int width, int height);
  void bind();         // draw into it (sets the GL viewport)
  static void unbind();  // back to the window
  unsigned texture() const { return texture_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  unsigned fbo_ = 0, texture_ = 0, depth_ = 0;
  int width_ = 0, height_ = 0;
};

// A symmetry plane: the rectangle from lo to hi (lo[axis] == hi[axis] is the plane), drawn
// translucent in its axis's colour and outlined on top of everything, so it shows from any side.
struct MirrorPlane {
  int axis = 0;
  glm::vec3 lo{0.0f}, hi{0.0f};
  bool operator==(const MirrorPlane& o) const { return axis == o.axis && lo == o.lo && hi == o.hi; }
  bool operator!=(const MirrorPlane& o) const { return !(*this == o); }
};

// What one view draws this frame.
struct Scene {
  MeshBuffers* mesh = nullptr;
  const ColorBatch* hoverTriangles = nullptr;  // drawn over the faces
  const ThickLines* hoverLines = nullptr;
  const ColorBatch* hoverPoints = nullptr;
  const ThickLines* selectedLines = nullptr;
  const ColorBatch* selectedPoints = nullptr;
  bool haveBox = false;
  glm::vec3 boxMin{0.0f}, boxMax{0.0f};
  std::vector<MirrorPlane> mirrorPlanes;  // symmetry mode
};

class Renderer {
 public:
  Renderer() = default;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  ~Renderer();
  // Compiles the shaders; false with error() on failure.
  bool init();
  const std::string& error() const { return error_; }

  // Sets viewport + scissor to the rectangle (framebuffer pixels, origin bottom-left) and clears it.
  void beginView(int x, int y, int width, int height, const glm::vec4& clear = palette::kBackground);
  // pixelScale: framebuffer pixels per UI point (points and line sizes follow it).
  void drawScene(const Scene& scene, const Camera& camera, const ViewSettings& settings, float pixelScale = 1.0f);
  void endView();

 private:
  void drawBatch(const ColorBatch& batch, unsigned mode, const glm::mat4& viewProj, float pointSize = 1.0f);
  void drawClipped(const ClippedLines& lines, const glm::mat4& viewProj);
  void drawThick(const ThickLines& lines, const glm::mat4& viewProj, const glm::vec2& viewport, float widthPixels);
  void updateGrid(const Camera& camera);
  void drawMirrorPlanes(const std::vector<MirrorPlane>& planes, const glm::mat4& viewProj, const glm::vec2& viewport,
                        float pixelScale);
  // The lit faces' program, in two variants: a PolyMesh's colour and tint per vertex, the live
  // surface's from its slot textures.
  struct LitProgram {
    unsigned id = 0;
    int viewProj = -1, view = -1, stripe = -1, opaquePass = -1;
    int firstSlot = -1, slotVertices = -1, rowShift = -1, tileSize = -1;  // the surface variant's
  };
  bool initLit(LitProgram& lit, bool surface);
  // Binds the program for `mesh`'s variant with the frame's uniforms.
  const LitProgram& useLit(const MeshBuffers& mesh, const glm::mat4& viewProj, const glm::mat4& view, float pixelScale,
                           bool opaquePass);
  LitProgram lit_, litSurface_;
  unsigned flatProgram_ = 0, thickProgram_ = 0, clippedProgram_ = 0;
  int clippedViewProj_ = -1;
  int thickViewProj_ = -1, thickViewport_ = -1, thickWidth_ = -1;
  int flatViewProj_ = -1, flatPointSize_ = -1, flatRound_ = -1, flatAlphaScale_ = -1;
  ColorBatch mirrorFill_;
  ClippedLines grid_, axes_, box_;
  ThickLines mirrorOutline_;
  std::vector<MirrorPlane> mirrorDrawn_;  // what mirrorFill_ and mirrorOutline_ hold
  int gridExtent_ = -1;
  glm::vec3 boxMinDrawn_{NAN}, boxMaxDrawn_{NAN};
  std::string error_;
  bool showSelection_ = true;  // this drawScene's ViewSettings::showSelection
};

}  // namespace bl::render
