#include "render/renderer.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>

#include <glm/gtc/type_ptr.hpp>

#include "render/gl.h"

namespace bl::render {

const char* glslHeader() {
#ifdef __EMSCRIPTEN__
  return "#version 300 es\nprecision highp float;\n";
#else
  return "#version 330 core\n";
#endif
}

namespace {

// SURFACE (the live surface): colour and selection per shell slot from two textures, a texel
// per slot; vertex gl_VertexID of a chunk is a point of slot uFirstSlot + gl_VertexID /
// uSlotVertices. Otherwise (a PolyMesh) they are vertex attributes.
const char* kLitVertex = R"(
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aNormal;
#ifdef SURFACE
uniform int uFirstSlot;
uniform int uSlotVertices;
uniform int uRowShift;
uniform sampler2D uSlotColors;
uniform sampler2D uSlotTint;
uniform highp usampler2D uSlotLook;
uniform highp sampler2D uSlotPlaces;
flat out uvec2 vTile;  // column + 1 | row << 16 (column 0: no tile); turn | mirror << 2 | ...
out vec2 vSt;          // the face's own tile coordinates, in cells
#else
layout(location = 2) in vec4 aColor;
layout(location = 3) in float aSelected;  // from its own buffer: the selection changes alone
#endif
uniform mat4 uViewProj;
uniform mat4 uView;
out vec3 vNormal;
out vec3 vViewPos;
out vec4 vColor;
out float vSelected;
void main() {
  vNormal = mat3(uView) * aNormal;
  vViewPos = (uView * vec4(aPos, 1.0)).xyz;
#ifdef SURFACE
  int slot = uFirstSlot + gl_VertexID / uSlotVertices;
  ivec2 texel = ivec2(slot & ((1 << uRowShift) - 1), slot >> uRowShift);
  vColor = texelFetch(uSlotColors, texel, 0);
  vSelected = texelFetch(uSlotTint, texel, 0).r;
  // The point's place in its slot, then in the face's tile coordinates (TileFrame: corners 0 and
  // 2, and which edge s runs along).
  uvec4 look = texelFetch(uSlotLook, texel, 0);
  int point = gl_VertexID - (gl_VertexID / uSlotVertices) * uSlotVertices;
  vec2 place = texelFetch(uSlotPlaces, ivec2(point, 0), 0).xy;
  vec2 c0 = vec2(float(int(look.z << 16u) >> 16), float(int(look.z) >> 16));
  vec2 c2 = vec2(float(int(look.w << 16u) >> 16), float(int(look.w) >> 16));
  vSt = mix(c0, c2, (look.y & 8u) != 0u ? place : place.yx);
  vTile = look.xy;
#else
  vColor = aColor;
  vSelected = aSelected;
#endif
  gl_Position = uViewProj * vec4(aPos, 1.0);
}
)";

// A headlight from the upper left of the eye, two-sided so the inside of a transparent model reads.
// A zero normal (a faceted slot of the live surface) means the triangle's own, which faces the eye.
const char* kLitFragment = R"(
in vec3 vNormal;
in vec3 vViewPos;
in vec4 vColor;
in float vSelected;
#ifdef SURFACE
flat in uvec2 vTile;
in vec2 vSt;
uniform highp sampler2D uAtlas;
uniform int uTileSize;  // 0: the model has no atlas
uniform highp sampler2D uMaterials;  // MeshBuffers::kMaterialsUnit
#endif
uniform float uStripeWidth;  // 0: the selection is not shown (a paint tool is on)
uniform int uOpaquePass;  // the opaque pass leaves translucent faces to the sorted pass
out vec4 fragColor;
void main() {
  if (uOpaquePass != 0 && vColor.a < 0.998) discard;  // below 255/255, with room for interpolation
  float len = length(vNormal);
  vec3 n;
  if (len > 1e-6)
    n = gl_FrontFacing ? vNormal / len : -vNormal / len;
  else
    n = normalize(cross(dFdx(vViewPos), dFdy(vViewPos)));
  float diffuse = max(dot(n, normalize(vec3(-0.35, 0.55, 1.0))), 0.0);
  float rim = max(dot(n, vec3(0.0, 0.0, 1.0)), 0.0);
  vec3 base = vColor.rgb;
  float alpha = vColor.a;
#ifdef SURFACE
  uint column = vTile.x & 0xffffu;
  if (uTileSize > 0 && column != 0u) {
    // The tile once per cell, its texel read as it is (sharp pixels, never a neighbour tile's):
    // turned (counter-clockwise), then mirrored, as tileCoords() in core/look/atlas.cpp.
    vec2 st = fract(vSt);
    for (uint i = 0u; i < (vTile.y & 3u); ++i) st = vec2(st.y, 1.0 - st.x);
    if ((vTile.y & 4u) != 0u) st.x = 1.0 - st.x;
    ivec2 inTile = clamp(ivec2(floor(vec2(st.x, 1.0 - st.y) * float(uTileSize))), ivec2(0), ivec2(uTileSize - 1));
    vec4 texel = texelFetch(uAtlas, ivec2(int(column) - 1, int(vTile.x >> 16u)) * uTileSize + inTile, 0);
    if (texel.a < 0.5) discard;  // cut-out pixels (leaves, glass panes' frames) are holes
    base *= texel.rgb;  // the face's colour tints its tile
  }
  // A material: its base colour tints; metal reflects the light as a highlight of its own colour
  // (rougher: wider and dimmer); emissive light is added whatever the light (it glows in shadow).
  uint material = vTile.y >> 16u;
  vec3 glow = vec3(0.0);
  float metallic = 0.0, roughness = 0.5;
  if (material != 0u) {
    ivec2 at = ivec2(3 * int(material & 255u), int(material >> 8u));
    vec4 m0 = texelFetch(uMaterials, at, 0), m1 = texelFetch(uMaterials, at + ivec2(1, 0), 0),
         m2 = texelFetch(uMaterials, at + ivec2(2, 0), 0);
    base *= m0.rgb;
    alpha *= m0.a;
    metallic = m1.x;
    roughness = m1.y;
    glow = m2.rgb * m1.w;
  }
#endif
  if (vSelected > 0.5 && uStripeWidth > 0.0) {
    // Diagonal stripes in screen space, red and pale red, or on a face whose own colour is near
    // those, blue and pale blue: selected faces read as such on every colour.
    vec3 mark = vec3(0.95, 0.10, 0.06), pale = vec3(1.0, 0.62, 0.56);
    if (min(distance(base, mark), distance(base, pale)) < 0.45) {
      mark = vec3(0.05, 0.45, 1.0);
      pale = vec3(0.62, 0.86, 1.0);
    }
    float stripe = step(0.5, fract((gl_FragCoord.x + gl_FragCoord.y) / uStripeWidth));
    base = mix(mark, pale, stripe);
    alpha = max(alpha, 0.75);
  }
#ifdef SURFACE
  vec3 lightDir = normalize(vec3(-0.35, 0.55, 1.0)), halfway = normalize(lightDir + vec3(0.0, 0.0, 1.0));
  float shininess = mix(256.0, 8.0, roughness);
  // (faces without a material keep the plain look they always had: no highlight)
  float highlight = material != 0u ? pow(max(dot(n, halfway), 0.0), shininess) * mix(0.25, 1.0, 1.0 - roughness) : 0.0;
  vec3 lit = base * (0.30 + 0.55 * diffuse * (1.0 - 0.8 * metallic) + 0.15 * rim) +
             mix(vec3(0.35), base, metallic) * highlight * (0.3 + 0.7 * metallic);
  fragColor = vec4(min(lit + glow, vec3(1.0)), alpha);
#else
  fragColor = vec4(base * (0.30 + 0.55 * diffuse + 0.15 * rim), alpha);
#endif
}
)";

const char* kFlatVertex = R"(
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec4 aColor;
uniform mat4 uViewProj;
uniform float uPointSize;
uniform float uAlphaScale;
out vec4 vColor;
void main() {
  vColor = vec4(aColor.rgb, aColor.a * uAlphaScale);
  gl_Position = uViewProj * vec4(aPos, 1.0);
  gl_PointSize = uPointSize;
}
)";

const char* kFlatFragment = R"(
in vec4 vColor;
uniform int uRound;
out vec4 fragColor;
void main() {
  if (uRound != 0 && length(gl_PointCoord - vec2(0.5)) > 0.5) discard;
  fragColor = vColor;
}
)";

struct ClippedVertex {
  glm::vec3 pos, other;
  glm::vec4 color;
};

const char* kClippedVertex = R"(
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aOther;
layout(location = 2) in vec4 aColor;
uniform mat4 uViewProj;
out vec4 vColor;
void main() {
  vec4 a = uViewProj * vec4(aPos, 1.0);
  vec4 b = uViewProj * vec4(aOther, 1.0);
  // In front of the near plane z + w > 0. An end behind it slides along the line to just in
  // front of it; a line wholly behind it stays so and is clipped away.
  float da = a.z + a.w, db = b.z + b.w;
  if (da < 0.0 && db > 0.0) a = mix(a, b, min(1.0, da / (da - db) + 1e-5));
  gl_Position = a;
  vColor = aColor;
}
)";

struct ThickVertex {
  glm::vec3 pos, other;
  glm::vec4 color;
  float side;  // -1 / +1: which side of the segment this corner of the quad lies on
};

const char* kThickVertex = R"(
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aOther;
layout(location = 2) in vec4 aColor;
layout(location = 3) in float aSide;
uniform mat4 uViewProj;
uniform vec2 uViewport;
uniform float uWidth;
out vec4 vColor;
void main() {
  vec4 a = uViewProj * vec4(aPos, 1.0);
  vec4 b = uViewProj * vec4(aOther, 1.0);
  vec2 dir = (b.xy / b.w - a.xy / a.w) * uViewport;
  float len = length(dir);
  dir = len > 1e-6 ? dir / len : vec2(1.0, 0.0);
  vec2 normal = vec2(-dir.y, dir.x);
  a.xy += normal * aSide * uWidth / uViewport * a.w;  // uWidth pixels across (2 NDC = viewport)
  gl_Position = a;
  vColor = aColor;
}
)";

unsigned compile(unsigned type, const char* body, const char* defines, std::string& error) {
  const unsigned shader = glCreateShader(type);
  const char* sources[3] = {glslHeader(), defines, body};
  glShaderSource(shader, 3, sources, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    error += std::string("shader: ") + log;
    glDeleteShader(shader);
    return 0;
  }
  return shader;
}

unsigned link(const char* vs, const char* fs, std::string& error, const char* defines = "") {
  const unsigned v = compile(GL_VERTEX_SHADER, vs, defines, error), f = compile(GL_FRAGMENT_SHADER, fs, defines, error);
  if (!v || !f) return 0;
  const unsigned program = glCreateProgram();
  glAttachShader(program, v);
  glAttachShader(program, f);
  glLinkProgram(program);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    error += std::string("link: ") + log;
    glDeleteProgram(program);
    return 0;
  }
  return program;
}

void setupColorVertexLayout() {
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(ColorVertex), (void*)offsetof(ColorVertex, pos));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(ColorVertex), (void*)offsetof(ColorVertex, color));
}

}  // namespace

// ---------------------------------------------------------------- ColorBatch

ColorBatch::~ColorBatch() {
  if (vbo_) glDeleteBuffers(1, &vbo_);
  if (vao_) glDeleteVertexArrays(1, &vao_);
}

void ColorBatch::ensure() {
  if (vao_) return;
  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &vbo_);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  setupColorVertexLayout();
  glBindVertexArray(0);
}

void ColorBatch::set(const std::vector<ColorVertex>& vertices) {
  ensure();
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices.size() * sizeof(ColorVertex)), vertices.data(), GL_DYNAMIC_DRAW);
  count_ = vertices.size();
}

// ---------------------------------------------------------------- ClippedLines

ClippedLines::~ClippedLines() {
  if (vbo_) glDeleteBuffers(1, &vbo_);
  if (vao_) glDeleteVertexArrays(1, &vao_);
}

void ClippedLines::set(const std::vector<ColorVertex>& segments) {
  if (!vao_) {
    glGenVertexArrays(1, &vao_);
    glGenBuffers(1, &vbo_);
    glBindVertexArray(vao_);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(ClippedVertex), (void*)offsetof(ClippedVertex, pos));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(ClippedVertex), (void*)offsetof(ClippedVertex, other));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, sizeof(ClippedVertex), (void*)offsetof(ClippedVertex, color));
    glBindVertexArray(0);
  }
  std::vector<ClippedVertex> ends;
  ends.reserve(segments.size());
  for (size_t i = 0; i + 1 < segments.size(); i += 2) {
    ends.push_back({segments[i].pos, segments[i + 1].pos, segments[i].color});
    ends.push_back({segments[i + 1].pos, segments[i].pos, segments[i + 1].color});
  }
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(ends.size() * sizeof(ClippedVertex)), ends.data(), GL_DYNAMIC_DRAW);
  count_ = ends.size();
}

// ---------------------------------------------------------------- ThickLines

ThickLines::~ThickLines() {
  if (vbo_) glDeleteBuffers(1, &vbo_);
  if (vao_) glDeleteVertexArrays(1, &vao_);
}

void ThickLines::set(const std::vector<ColorVertex>& segments) {
  if (!vao_) {
    glGenVertexArrays(1, &vao_);
    glGenBuffers(1, &vbo_);
    glBindVertexArray(vao_);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(ThickVertex), (void*)offsetof(ThickVertex, pos));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(ThickVertex), (void*)offsetof(ThickVertex, other));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, sizeof(ThickVertex), (void*)offsetof(ThickVertex, color));
    glEnableVertexAttribArray(3);
    glVertexAttribPointer(3, 1, GL_FLOAT, GL_FALSE, sizeof(ThickVertex), (void*)offsetof(ThickVertex, side));
    glBindVertexArray(0);
  }
  std::vector<ThickVertex> quads;
  quads.reserve(segments.size() * 3);
  for (size_t i = 0; i + 1 < segments.size(); i += 2) {
    const ColorVertex& a = segments[i];
    const ColorVertex& b = segments[i + 1];
    // Seen from b, the sides swap: "other" points back, so b's side is negated.
    const ThickVertex a0{a.pos, b.pos, a.color, -1.0f}, a1{a.pos, b.pos, a.color, 1.0f};
    const ThickVertex b0{b.pos, a.pos, b.color, 1.0f}, b1{b.pos, a.pos, b.color, -1.0f};
    for (const ThickVertex& v : {a0, a1, b1, a0, b1, b0}) quads.push_back(v);
  }
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(quads.size() * sizeof(ThickVertex)), quads.data(), GL_DYNAMIC_DRAW);
  count_ = quads.size();
}

// ---------------------------------------------------------------- RenderTarget

RenderTarget::~RenderTarget() {
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  if (texture_) glDeleteTextures(1, &texture_);
  if (depth_) glDeleteRenderbuffers(1, &depth_);
}

void RenderTarget::resize(int width, int height) {
  width = std::max(width, 1);
  height = std::max(height, 1);
  if (fbo_ && width == width_ && height == height_) return;
  width_ = width;
  height_ = height;
  if (!fbo_) {
    glGenFramebuffers(1, &fbo_);
    glGenTextures(1, &texture_);
    glGenRenderbuffers(1, &depth_);
  }
  glBindTexture(GL_TEXTURE_2D, texture_);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture_, 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void RenderTarget::bind() {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, width_, height_);
}

void RenderTarget::unbind() { glBindFramebuffer(GL_FRAMEBUFFER, 0); }

// ---------------------------------------------------------------- Renderer

Renderer::~Renderer() {
  for (unsigned p : {lit_.id, litSurface_.id})
    if (p) glDeleteProgram(p);
  if (flatProgram_) glDeleteProgram(flatProgram_);
  if (clippedProgram_) glDeleteProgram(clippedProgram_);
  if (thickProgram_) glDeleteProgram(thickProgram_);
}

bool Renderer::init() {
  error_.clear();
  flatProgram_ = link(kFlatVertex, kFlatFragment, error_);
  thickProgram_ = link(kThickVertex, kFlatFragment, error_);
  clippedProgram_ = link(kClippedVertex, kFlatFragment, error_);
  if (!initLit(lit_, false) || !initLit(litSurface_, true) || !flatProgram_ || !thickProgram_ || !clippedProgram_) return false;
  clippedViewProj_ = glGetUniformLocation(clippedProgram_, "uViewProj");
  thickViewProj_ = glGetUniformLocation(thickProgram_, "uViewProj");
  thickViewport_ = glGetUniformLocation(thickProgram_, "uViewport");
  thickWidth_ = glGetUniformLocation(thickProgram_, "uWidth");
  flatViewProj_ = glGetUniformLocation(flatProgram_, "uViewProj");
  flatPointSize_ = glGetUniformLocation(flatProgram_, "uPointSize");
  flatRound_ = glGetUniformLocation(flatProgram_, "uRound");
  flatAlphaScale_ = glGetUniformLocation(flatProgram_, "uAlphaScale");

  return true;
}

bool Renderer::initLit(LitProgram& lit, bool surface) {
  lit.id = link(kLitVertex, kLitFragment, error_, surface ? "#define SURFACE\n" : "");
  if (!lit.id) return false;
  lit.viewProj = glGetUniformLocation(lit.id, "uViewProj");
  lit.view = glGetUniformLocation(lit.id, "uView");
  lit.stripe = glGetUniformLocation(lit.id, "uStripeWidth");
  lit.opaquePass = glGetUniformLocation(lit.id, "uOpaquePass");
  if (surface) {
    lit.firstSlot = glGetUniformLocation(lit.id, "uFirstSlot");
    lit.slotVertices = glGetUniformLocation(lit.id, "uSlotVertices");
    lit.rowShift = glGetUniformLocation(lit.id, "uRowShift");
    glUseProgram(lit.id);
    glUniform1i(glGetUniformLocation(lit.id, "uSlotColors"), MeshBuffers::kSlotColorUnit);
    glUniform1i(glGetUniformLocation(lit.id, "uSlotTint"), MeshBuffers::kSlotTintUnit);
    glUniform1i(glGetUniformLocation(lit.id, "uSlotLook"), MeshBuffers::kSlotLookUnit);
    glUniform1i(glGetUniformLocation(lit.id, "uSlotPlaces"), MeshBuffers::kSlotPlacesUnit);
    glUniform1i(glGetUniformLocation(lit.id, "uAtlas"), MeshBuffers::kAtlasUnit);
    glUniform1i(glGetUniformLocation(lit.id, "uMaterials"), MeshBuffers::kMaterialsUnit);
    lit.tileSize = glGetUniformLocation(lit.id, "uTileSize");
    glUseProgram(0);
  }
  return true;
}

const Renderer::LitProgram& Renderer::useLit(const MeshBuffers& mesh, const glm::mat4& viewProj, const glm::mat4& view,
                                             float pixelScale, bool opaquePass) {
  const LitProgram& lit = mesh.holdsSurface() ? litSurface_ : lit_;
  glUseProgram(lit.id);
  glUniformMatrix4fv(lit.viewProj, 1, GL_FALSE, glm::value_ptr(viewProj));
  glUniformMatrix4fv(lit.view, 1, GL_FALSE, glm::value_ptr(view));
  glUniform1f(lit.stripe, showSelection_ ? 10.0f * pixelScale : 0.0f);
  glUniform1i(lit.opaquePass, opaquePass ? 1 : 0);
  if (mesh.holdsSurface()) {
    glUniform1i(lit.slotVertices, mesh.slotVertices());
    glUniform1i(lit.rowShift, mesh.slotRowShift());
    glUniform1i(lit.firstSlot, 0);  // the translucent pass draws from vertex 0
    glUniform1i(lit.tileSize, mesh.atlasTileSize());
    mesh.bindSlotTextures();
  }
  return lit;
}

void Renderer::beginView(int x, int y, int width, int height, const glm::vec4& clear) {
  glViewport(x, y, width, height);
  glEnable(GL_SCISSOR_TEST);
  glScissor(x, y, width, height);
  glClearColor(clear.r, clear.g, clear.b, clear.a);
  glDepthMask(GL_TRUE);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

void Renderer::endView() {
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_POLYGON_OFFSET_FILL);
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
  glBindVertexArray(0);
  glUseProgram(0);
}

// The symmetry planes' thick outlines are cut into short segments: a thick line's quad is laid
// out from both ends' screen positions, which mean nothing for an end behind the eye.
static void addSegmentedLine(std::vector<ColorVertex>& out, glm::vec3 a, glm::vec3 b, const glm::vec4& color, float maxLength) {
  const int pieces = std::max(1, int(std::ceil(glm::length(b - a) / maxLength)));
  for (int i = 0; i < pieces; ++i) {
    out.push_back({glm::mix(a, b, float(i) / pieces), color});
    out.push_back({glm::mix(a, b, float(i + 1) / pieces), color});
  }
}

void Renderer::updateGrid(const Camera& camera) {
  // The grid grows with the view so it always reaches the horizon of what is looked at.
  const float reach = glm::length(glm::vec2(camera.target.x, camera.target.z)) + camera.distance * 2.0f;
  const int extent = std::clamp(int(std::ceil(reach / 10.0f)) * 10, 10, 2000);
  if (extent == gridExtent_) return;
  gridExtent_ = extent;
  // Unit lines while they lie a few pixels apart; past that every tenth (a unit grid 300 wide
  // is a grey moire of 600 lines).
  const int step = extent > 200 ? 10 : 1;
  const float e = float(extent);
  std::vector<ColorVertex> lines;
  for (int i = -extent; i <= extent; i += step) {
    if (i == 0) continue;  // the axes are drawn there
    const float alpha = (i % (step * 10) == 0) ? 0.45f : 0.18f;
    const glm::vec4 color(0.85f, 0.85f, 0.85f, alpha);
    for (const glm::vec3& p : {glm::vec3(float(i), 0.0f, -e), glm::vec3(float(i), 0.0f, e), glm::vec3(-e, 0.0f, float(i)),
                               glm::vec3(e, 0.0f, float(i))})
      lines.push_back({p, color});
  }
  grid_.set(lines);

  // The axes: x red, y green, z blue; bright on the positive side, dim on the negative one.
  std::vector<ColorVertex> axes;
  for (int a = 0; a < 3; ++a) {
    glm::vec4 color(0.0f, 0.0f, 0.0f, 1.0f);
    color[a] = 0.95f;
    if (a == 1) color = {0.25f, 0.85f, 0.25f, 1.0f};
    const glm::vec4 dim = color * glm::vec4(0.55f, 0.55f, 0.55f, 0.8f);
    glm::vec3 dir(0.0f);
    dir[a] = e;
    for (const ColorVertex& v : {ColorVertex{glm::vec3(0.0f), color}, ColorVertex{dir, color},
                                 ColorVertex{glm::vec3(0.0f), dim}, ColorVertex{-dir, dim}})
      axes.push_back(v);
  }
  axes_.set(axes);
}

void Renderer::drawMirrorPlanes(const std::vector<MirrorPlane>& planes, const glm::mat4& viewProj, const glm::vec2& viewport,
                                float pixelScale) {
  if (planes != mirrorDrawn_) {
    mirrorDrawn_ = planes;
    std::vector<ColorVertex> fill, outline;
    for (const MirrorPlane& p : planes) {
      glm::vec4 colour(0.95f, 0.25f, 0.25f, 1.0f);  // the axes' colours: x red, y green, z blue
      if (p.axis == 1) colour = {0.3f, 0.85f, 0.3f, 1.0f};
      if (p.axis == 2) colour = {0.3f, 0.45f, 1.0f, 1.0f};
      const int u = (p.axis + 1) % 3, v = (p.axis + 2) % 3;
      auto at = [&](float a, float b) {
        glm::vec3 q = p.lo;
        q[u] = glm::mix(p.lo[u], p.hi[u], a);
        q[v] = glm::mix(p.lo[v], p.hi[v], b);
        return q;
      };
      // The fill in tiles of about two units: a plane reaching behind the eye clips tile by tile.
      const int nu = std::clamp(int(std::ceil((p.hi[u] - p.lo[u]) / 2.0f)), 1, 64);
      const int nv = std::clamp(int(std::ceil((p.hi[v] - p.lo[v]) / 2.0f)), 1, 64);
      const glm::vec4 translucent(colour.r, colour.g, colour.b, 0.16f);
      for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
          const float a0 = float(i) / nu, a1 = float(i + 1) / nu, b0 = float(j) / nv, b1 = float(j + 1) / nv;
          for (const glm::vec3& q : {at(a0, b0), at(a1, b0), at(a1, b1), at(a0, b0), at(a1, b1), at(a0, b1)})
            fill.push_back({q, translucent});
        }
      const glm::vec4 line(colour.r, colour.g, colour.b, 0.85f);
      const glm::vec3 corners[4] = {at(0, 0), at(1, 0), at(1, 1), at(0, 1)};
      for (int k = 0; k < 4; ++k) addSegmentedLine(outline, corners[k], corners[(k + 1) % 4], line, 2.0f);
      // A cross through the middle shows the plane's lie when it is seen almost face on.
      const glm::vec4 faint(colour.r, colour.g, colour.b, 0.45f);
      addSegmentedLine(outline, at(0.5f, 0), at(0.5f, 1), faint, 2.0f);
      addSegmentedLine(outline, at(0, 0.5f), at(1, 0.5f), faint, 2.0f);
    }
    mirrorFill_.set(fill);
    mirrorOutline_.set(outline);
  }
  // The fill is hidden by the model in front of it but hides nothing; the outline shows through.
  glDepthMask(GL_FALSE);
  drawBatch(mirrorFill_, GL_TRIANGLES, viewProj);
  glDisable(GL_DEPTH_TEST);
  drawThick(mirrorOutline_, viewProj, viewport, 2.0f * pixelScale);
  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
}

void Renderer::drawBatch(const ColorBatch& batch, unsigned mode, const glm::mat4& viewProj, float pointSize) {
  if (batch.size() == 0) return;
  glUseProgram(flatProgram_);
  glUniformMatrix4fv(flatViewProj_, 1, GL_FALSE, glm::value_ptr(viewProj));
  glUniform1f(flatPointSize_, pointSize);
  glUniform1i(flatRound_, mode == GL_POINTS ? 1 : 0);
  glUniform1f(flatAlphaScale_, 1.0f);
  glBindVertexArray(batch.vao_);
  glDrawArrays(mode, 0, GLsizei(batch.size()));
}

void Renderer::drawClipped(const ClippedLines& lines, const glm::mat4& viewProj) {
  if (lines.size() == 0) return;
  glUseProgram(clippedProgram_);
  glUniformMatrix4fv(clippedViewProj_, 1, GL_FALSE, glm::value_ptr(viewProj));
  glBindVertexArray(lines.vao_);
  glDrawArrays(GL_LINES, 0, GLsizei(lines.size()));
}

void Renderer::drawThick(const ThickLines& lines, const glm::mat4& viewProj, const glm::vec2& viewport, float widthPixels) {
  if (lines.size() == 0) return;
  glUseProgram(thickProgram_);
  glUniformMatrix4fv(thickViewProj_, 1, GL_FALSE, glm::value_ptr(viewProj));
  glUniform2f(thickViewport_, viewport.x, viewport.y);
  glUniform1f(thickWidth_, widthPixels);
  glUniform1i(glGetUniformLocation(thickProgram_, "uRound"), 0);
  // Pulled towards the eye: half of each quad would otherwise sink into the faces it lies on.
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(-2.0f, -8.0f);
  glBindVertexArray(lines.vao_);
  glDrawArrays(GL_TRIANGLES, 0, GLsizei(lines.size()));
  glDisable(GL_POLYGON_OFFSET_FILL);
}

void Renderer::drawScene(const Scene& scene, const Camera& camera, const ViewSettings& settings, float pixelScale) {
  const glm::mat4 view = camera.view(), viewProj = camera.projection() * view;
  showSelection_ = settings.showSelection;
#ifndef __EMSCRIPTEN__
  glEnable(GL_PROGRAM_POINT_SIZE);  // always on in GLES / WebGL2
#endif
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);

  // Grid first without depth writes: faces lying on y = 0 cover it without fighting.
  if (settings.showGrid) {
    updateGrid(camera);
    glDepthMask(GL_FALSE);
    drawClipped(grid_, viewProj);
    glDepthMask(GL_TRUE);
  }

  MeshBuffers* mesh = scene.mesh;
  const bool haveMesh = mesh && !mesh->empty();
  if (haveMesh && settings.mode == DrawMode::Solid && mesh->hasTriangles()) {
    glDisable(GL_BLEND);
    glEnable(GL_POLYGON_OFFSET_FILL);  // faces a little behind, so their edges stay on top
    glPolygonOffset(1.0f, 1.0f);
    mesh->drawTriangles(useLit(*mesh, viewProj, view, pixelScale, true).firstSlot);
    glDisable(GL_POLYGON_OFFSET_FILL);
    glEnable(GL_BLEND);
  }

  if (haveMesh && settings.mode != DrawMode::BoundingBox) {
    const bool wire = settings.mode == DrawMode::Wireframe;
    if (wire) glDisable(GL_DEPTH_TEST);  // wireframe shows the hidden edges too
    glUseProgram(flatProgram_);
    glUniformMatrix4fv(flatViewProj_, 1, GL_FALSE, glm::value_ptr(viewProj));
    glUniform1f(flatPointSize_, 1.0f);
    glUniform1i(flatRound_, 0);
    // Edges fade out as they get denser than a few pixels: a big model seen whole shows its
    // shape, not a solid mesh of lines. Wireframe keeps them (they are all there is).
    const float pixelsPerUnit = camera.viewport.y / (2.0f * camera.distance * std::tan(camera.fovY * 0.5f));
    auto fade = [&](float meanLength, float from, float span, float floor) {
      if (wire) return 1.0f;
      return std::clamp((meanLength * pixelsPerUnit / pixelScale - from) / span, floor, 1.0f);
    };
    // Edge colours come as a constant attribute: the edge VAOs read positions only.
    if ((settings.showCubeEdges || wire) && mesh->hasCubeEdges()) {
      glUniform1f(flatAlphaScale_, fade(mesh->meanCubeEdge(), 3.0f, 6.0f, 0.15f));
      glVertexAttrib4fv(1, glm::value_ptr(palette::kCubeEdge));
      mesh->drawCubeEdges();
    }
    if ((settings.showSubdivEdges || wire) && mesh->hasSubdivEdges()) {
      glUniform1f(flatAlphaScale_, fade(mesh->meanSubdivEdge(), 5.0f, 10.0f, 0.0f));
      glVertexAttrib4fv(1, glm::value_ptr(palette::kSubdivEdge));
      mesh->drawSubdivEdges();
    }
    glEnable(GL_DEPTH_TEST);
  }

  if (settings.showAxes) {
    updateGrid(camera);
    drawClipped(axes_, viewProj);
  }

  if (!scene.mirrorPlanes.empty()) drawMirrorPlanes(scene.mirrorPlanes, viewProj, camera.viewport, pixelScale);

  if (scene.hoverTriangles && settings.mode != DrawMode::BoundingBox) {
    glDepthMask(GL_FALSE);
    if (settings.mode == DrawMode::Wireframe) glDisable(GL_DEPTH_TEST);
    drawBatch(*scene.hoverTriangles, GL_TRIANGLES, viewProj);
    glEnable(GL_DEPTH_TEST);
    glDepthMask(GL_TRUE);
  }

  // Transparent faces last, back to front, reading but not writing depth.
  if (haveMesh && settings.mode == DrawMode::Solid && !mesh->transparentTris_.empty()) {
    mesh->sortTransparent(camera.eye());
    glDepthMask(GL_FALSE);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 1.0f);
    useLit(*mesh, viewProj, view, pixelScale, false);
    glBindVertexArray(mesh->transparentVao_);
    glDrawElements(GL_TRIANGLES, GLsizei(mesh->order_.size()), GL_UNSIGNED_INT, nullptr);
    glDisable(GL_POLYGON_OFFSET_FILL);
    glDepthMask(GL_TRUE);
  }

  if (settings.mode == DrawMode::BoundingBox && scene.haveBox) {
    if (scene.boxMin != boxMinDrawn_ || scene.boxMax != boxMaxDrawn_) {
      boxMinDrawn_ = scene.boxMin;
      boxMaxDrawn_ = scene.boxMax;
      std::vector<ColorVertex> lines;
      const glm::vec3 lo = scene.boxMin, hi = scene.boxMax;
      for (const auto& [a, b] : boxEdges(lo, hi)) {
        lines.push_back({a, palette::kBoundingBox});
        lines.push_back({b, palette::kBoundingBox});
      }
      box_.set(lines);
    }
    drawClipped(box_, viewProj);
  }

  if (settings.mode != DrawMode::Solid) glDisable(GL_DEPTH_TEST);
  if (scene.hoverLines) drawThick(*scene.hoverLines, viewProj, camera.viewport, 4.0f * pixelScale);
  glEnable(GL_DEPTH_TEST);
  if (scene.selectedLines) {
    if (settings.mode != DrawMode::Solid) glDisable(GL_DEPTH_TEST);
    drawThick(*scene.selectedLines, viewProj, camera.viewport, 3.0f * pixelScale);
    glEnable(GL_DEPTH_TEST);
  }
  // Selected vertices stay visible through the surface: in a subdivided view the lattice
  // points of the cubes lie inside the smoothed shape.
  if (scene.selectedPoints || scene.hoverPoints) {
    glDisable(GL_DEPTH_TEST);
    if (scene.selectedPoints) drawBatch(*scene.selectedPoints, GL_POINTS, viewProj, 9.0f * pixelScale);
    if (scene.hoverPoints) drawBatch(*scene.hoverPoints, GL_POINTS, viewProj, 11.0f * pixelScale);
    glEnable(GL_DEPTH_TEST);
  }
}

}  // namespace bl::render
